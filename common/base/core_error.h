/* Error codes of the portable core: 0 = OK, negative = a specific call error. */
#ifndef CORE_ERROR_H
#define CORE_ERROR_H

typedef enum {
    CORE_OK = 0,
    CORE_ERR_NULL = -1,     /* a required pointer was NULL */
    CORE_ERR_PARAM = -2,    /* a parameter is outside its physical range (see the module header) */
    CORE_ERR_RANGE = -3,    /* an input is outside the range the model supports */
    CORE_ERR_EMPTY = -4,    /* a table or trace has too few samples */
    CORE_ERR_ORDER = -5,    /* a table's abscissa is not strictly increasing */
    CORE_ERR_OVERFLOW = -6, /* an integer accumulator would overflow */
} core_err_t;

#endif
