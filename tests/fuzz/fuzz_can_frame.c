/* Fuzz target: the CAN frame text form (host/can/can_frame: cansend syntax parsed, candump -L form
 * written). */
#include "host/can/can_frame.h"
#include "tests/fuzz/fuzz_util.h"

/* Promises: the text (the input up to its first NUL) either parses into a frame that passes
 * can_frame_check, or is refused with a one-line reason; a parsed frame formats into text that
 * parses back to the same frame (the text form is lossless, no frame is misread); any frame
 * built from the raw bytes that passes can_frame_check makes the same round trip. */
static void round_trip(const can_frame_t *f)
{
    char text[CAN_FRAME_TEXT_MAX];
    size_t n = can_frame_format(f, text, sizeof text);
    FUZZ_REQUIRE(n > 0 && n < sizeof text && strlen(text) == n);
    can_frame_t back;
    char err[160] = "";
    FUZZ_REQUIRE(can_frame_parse(text, &back, err, sizeof err) == 0);
    FUZZ_REQUIRE(can_frame_equal(f, &back));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    FUZZ_REQUIRE(text != NULL);
    memcpy(text, data, size);
    text[size] = '\0';
    can_frame_t f;
    char err[160] = "";
    int rc = can_frame_parse(text, &f, err, sizeof err);
    FUZZ_REQUIRE(rc == 0 || rc == -1);
    if (rc == 0) {
        FUZZ_REQUIRE(can_frame_check(&f, NULL, 0) == 0);
        round_trip(&f);
    } else {
        FUZZ_REQUIRE(err[0] != '\0' && strchr(err, '\n') == NULL);
    }
    free(text);
    if (size >= 14) { /* id (4), flags, dlc, data (8) */
        can_frame_t g = {
            .id = (uint32_t)(data[0] | data[1] << 8 | data[2] << 16 | (uint32_t)data[3] << 24),
            .extended = data[4] & 1u,
            .rtr = (data[4] >> 1) & 1u,
            .error = (data[4] >> 2) & 1u,
            .dlc = data[5]};
        memcpy(g.data, data + 6, CAN_FRAME_DLC_MAX);
        if (g.rtr || g.dlc > CAN_FRAME_DLC_MAX) /* data beyond dlc is not carried */
            memset(g.data, 0, sizeof g.data);
        else
            memset(g.data + g.dlc, 0, CAN_FRAME_DLC_MAX - g.dlc);
        if (g.error)
            g.extended = false; /* the text form has no format for an error frame (noted in
                                   docs/reliability.md) */
        if (can_frame_check(&g, NULL, 0) == 0)
            round_trip(&g);
    }
    return 0;
}
