/* SDO abort codes (CiA 301 table 22) in words, for messages and logs. */
#include "host/canopen/co_sdo_abort.h"

#include <stddef.h>

#include "common/link/canopen_sdo.h"

static const struct {
    uint32_t code;
    const char *text;
} abort_texts[] = {
    {CANOPEN_SDO_ABORT_TOGGLE, "toggle bit not alternated"},
    {CANOPEN_SDO_ABORT_TIMEOUT, "SDO protocol timed out"},
    {CANOPEN_SDO_ABORT_COMMAND, "client/server command specifier not valid or unknown"},
    {0x05040002u, "invalid block size"},
    {0x05040003u, "invalid sequence number"},
    {0x05040004u, "CRC error"},
    {CANOPEN_SDO_ABORT_OUT_OF_MEMORY, "out of memory"},
    {CANOPEN_SDO_ABORT_UNSUPPORTED, "unsupported access to an object"},
    {CANOPEN_SDO_ABORT_WRITE_ONLY, "attempt to read a write-only object"},
    {CANOPEN_SDO_ABORT_READ_ONLY, "attempt to write a read-only object"},
    {CANOPEN_SDO_ABORT_NO_OBJECT, "object does not exist in the object dictionary"},
    {CANOPEN_SDO_ABORT_NOT_MAPPABLE, "object cannot be mapped to the PDO"},
    {CANOPEN_SDO_ABORT_PDO_LENGTH, "number and length of the objects would exceed the PDO length"},
    {CANOPEN_SDO_ABORT_PARAM_INCOMPATIBLE, "general parameter incompatibility"},
    {0x06040047u, "general internal incompatibility in the device"},
    {CANOPEN_SDO_ABORT_HARDWARE, "access failed due to a hardware error"},
    {CANOPEN_SDO_ABORT_TYPE_LENGTH,
     "data type does not match, length of service parameter does not match"},
    {CANOPEN_SDO_ABORT_TYPE_TOO_HIGH,
     "data type does not match, length of service parameter too high"},
    {CANOPEN_SDO_ABORT_TYPE_TOO_LOW,
     "data type does not match, length of service parameter too low"},
    {CANOPEN_SDO_ABORT_NO_SUB, "sub-index does not exist"},
    {CANOPEN_SDO_ABORT_INVALID_VALUE, "invalid value for parameter (download only)"},
    {CANOPEN_SDO_ABORT_VALUE_TOO_HIGH, "value of parameter written too high"},
    {CANOPEN_SDO_ABORT_VALUE_TOO_LOW, "value of parameter written too low"},
    {0x06090036u, "maximum value is less than minimum value"},
    {0x060A0023u, "resource not available: SDO connection"},
    {CANOPEN_SDO_ABORT_GENERAL, "general error"},
    {CANOPEN_SDO_ABORT_STORE, "data cannot be transferred or stored to the application"},
    {CANOPEN_SDO_ABORT_LOCAL_CONTROL,
     "data cannot be transferred or stored because of local control"},
    {CANOPEN_SDO_ABORT_DEVICE_STATE,
     "data cannot be transferred or stored because of the present device state"},
    {0x08000023u, "object dictionary not present or dynamic generation failed"},
    {0x08000024u, "no data available"},
};

const char *co_sdo_abort_text(uint32_t code)
{
    for (size_t i = 0; i < sizeof abort_texts / sizeof abort_texts[0]; i++)
        if (abort_texts[i].code == code)
            return abort_texts[i].text;
    return "unknown abort code";
}
