# Firmware images for the two Uno boards (included by the top Makefile): make firmware, make flash.
#   build/avr/<role>.elf/.hex/.map, avr-size after every link.
#   make flash BOARD=vcu|speed PORT=/dev/ttyACM0, make flash-all PORT_VCU=... PORT_SPEED=...
# The images are built with link-time optimisation and call prologues (-flto -mcall-prologues
# -fno-inline-small-functions -fno-split-wide-types -fno-move-loop-invariants): 5.5 KB less flash
# than plain -Os; -fconserve-stack (inlining that grows a frame refused) -fno-gcse -fno-tree-pre
# -mstrict-X: 936 B less flash and 48 B less peak stack on the VCU, the worst control step within
# 6 cycles, 64 B less flash on the speed board (docs/firmware.md). common/ is
# therefore compiled a second time for the firmware, into build/avr/fw/ (avr-check keeps its own).

FW_BOARD   ?= uno
FW_ROLES   := speed vcu
FW_OPT     := -flto -mcall-prologues -fno-inline-small-functions -fno-split-wide-types -fno-move-loop-invariants \
              -fconserve-stack -fno-gcse -fno-tree-pre -mstrict-X
FW_CFLAGS   = $(AVR_CFLAGS) $(FW_OPT) -DVCU_TABLE_REFERENCE_ONLY=1 -DSOC_COUNTER_SHORT_DIVISION_ONLY=1 \
              -DCYCLE_CODE_EXTERNAL_READ=1
FW_LDFLAGS := -mmcu=$(AVR_MCU) -Os $(FW_OPT) -Wl,--gc-sections -Wl,--relax
FWB        := $(AVRB)/fw
FW_UDDS_GEN := $(FWB)/gen/udds_image.c
FW_COEF_GEN := $(FWB)/gen/vcu_coef_image.c
FW_COEF_TOOL := $(FWB)/tools/vcu_coef_image
FW_COMMON_LIB := $(FWB)/libcommon.a
FW_COMMON_OBJ := $(COMMON_SRC:%.c=$(FWB)/%.o)

# Board HAL modules each image uses (each module brings its interrupt handlers).
FW_SPEED_HAL := hal_time hal_hall hal_i2c_slave hal_wdt hal_gpio
FW_VCU_HAL   := hal_time hal_uart hal_i2c_master hal_adc hal_pwm hal_wdt hal_nv hal_gpio
FW_SPEED_OBJ = $(patsubst %.c,$(FWB)/%.o,$(wildcard firmware/speed/*.c)) \
               $(FW_SPEED_HAL:%=$(FWB)/boards/$(FW_BOARD)/%.o)
FW_VCU_OBJ   = $(patsubst %.c,$(FWB)/%.o,$(wildcard firmware/vcu/*.c)) $(FW_UDDS_GEN:.c=.o) $(FW_COEF_GEN:.c=.o) \
               $(FW_VCU_HAL:%=$(FWB)/boards/$(FW_BOARD)/%.o)

.PHONY: firmware flash
firmware: $(FW_ROLES:%=$(AVRB)/%.elf) $(FW_ROLES:%=$(AVRB)/%.hex) $(AVRB)/vcu.eep

$(FWB)/common/%.o: common/%.c
	$(MSG) AVRCC $<
	@mkdir -p $(@D)
	$(Q)$(AVR_CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

$(FWB)/boards/%.o: boards/%.c
	$(MSG) AVRCC $<
	@mkdir -p $(@D)
	$(Q)$(AVR_CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

$(FWB)/firmware/%.o: firmware/%.c
	$(MSG) AVRCC $<
	@mkdir -p $(@D)
	$(Q)$(AVR_CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

$(FWB)/gen/%.o: $(FWB)/gen/%.c
	$(MSG) AVRCC $<
	$(Q)$(AVR_CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

$(FW_COMMON_LIB): $(FW_COMMON_OBJ)
	$(MSG) AR $@
	$(Q)rm -f $@ && avr-gcc-ar rcs $@ $^

# The VCU's EEPROM image (vcu.elf's .eeprom section, vcu.eep): the UDDS as its default drive cycle,
# generated from data/cycles/udds.csv by a host build tool (not for hand edits). Samples are whole
# 0.1 mph steps (0..567) in the Rice code of their second differences of common/vehicle/cycle_code
# (766 B; 1,713 B 10-bit packed, 2,740 B as 16-bit words) behind the 8 B header of
# common/vehicle/cycle_image. The Uno's optiboot cannot write the EEPROM: over USB the image goes
# in through the firmware (make flash runs hevlab hev monitor --load-cycle after avrdude).
FW_PACK_TOOL := $(FWB)/tools/cycle_pack
FW_PACK_SRC := firmware/tools/cycle_pack.c firmware/tools/cycle_pack_read.c common/vehicle/cycle_code.c \
               common/vehicle/cycle_image.c common/base/crc.c
$(FW_PACK_TOOL): $(FW_PACK_SRC) firmware/tools/cycle_pack_read.h common/vehicle/cycle_code.h \
                 common/vehicle/cycle_image.h common/base/rom.h firmware/vcu/nv_layout.h firmware/firmware.mk
	$(MSG) HOSTCC $@
	@mkdir -p $(@D)
	$(Q)$(CC) -std=c99 -O2 -Wall -Wextra -Werror -I. -o $@ $(FW_PACK_SRC) -lm

$(FW_UDDS_GEN): data/cycles/udds.csv $(FW_PACK_TOOL)
	$(MSG) GEN $@
	@mkdir -p $(@D)
	$(Q)$(FW_PACK_TOOL) $< > $@.tmp && mv $@.tmp $@

# The VCU's compiled coefficients (vcu_coef_t) in flash: a host build tool runs vcu_defaults() and
# vcu_compile() and prints the result, so the firmware carries no float derivation code.
$(FW_COEF_TOOL): firmware/tools/vcu_coef_image.c $(COMMON_SRC) $(shell find common -name '*.h') firmware/firmware.mk
	$(MSG) HOSTCC $@
	@mkdir -p $(@D)
	$(Q)$(CC) -std=c99 -O2 -Wall -Wextra -Werror -I. -o $@ firmware/tools/vcu_coef_image.c $(COMMON_SRC) -lm

$(FW_COEF_GEN): $(FW_COEF_TOOL)
	$(MSG) GEN $@
	@mkdir -p $(@D)
	$(Q)$< > $@.tmp && mv $@.tmp $@

$(AVRB)/speed.elf: $(FW_SPEED_OBJ) $(FW_COMMON_LIB)
	$(MSG) LD $@
	$(Q)$(AVR_CC) $(FW_LDFLAGS) -Wl,-Map,$(@:.elf=.map) -o $@ $(FW_SPEED_OBJ) $(FW_COMMON_LIB) -lm
	$(Q)avr-size $@

$(AVRB)/vcu.elf: $(FW_VCU_OBJ) $(FW_COMMON_LIB)
	$(MSG) LD $@
	$(Q)$(AVR_CC) $(FW_LDFLAGS) -Wl,-Map,$(@:.elf=.map) -o $@ $(FW_VCU_OBJ) $(FW_COMMON_LIB) -lm
	$(Q)avr-size $@

# AVR test images (tests/avr/): the cross-target arithmetic check run by tests/unit/test_avr_arith.c,
# built with the firmware's flags (the same inlining and assembly as in the control step).
.PHONY: avr-tests
avr-tests: $(AVRB)/test_arith.elf

$(FWB)/tests/avr/%.o: tests/avr/%.c
	$(MSG) AVRCC $<
	@mkdir -p $(@D)
	$(Q)$(AVR_CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

$(AVRB)/test_arith.elf: $(FWB)/tests/avr/arith_main.o $(FWB)/tests/avr/arith_cases.o $(FW_COMMON_LIB)
	$(MSG) LD $@
	$(Q)$(AVR_CC) $(FW_LDFLAGS) -o $@ $^

$(AVRB)/%.hex: $(AVRB)/%.elf
	$(MSG) HEX $@
	$(Q)avr-objcopy -O ihex -R .eeprom $< $@

# the EEPROM image for an ISP programmer (avrdude -U eeprom:w:vcu.eep:i)
$(AVRB)/%.eep: $(AVRB)/%.elf
	$(MSG) EEP $@
	$(Q)avr-objcopy -O ihex -j .eeprom --change-section-lma .eeprom=0 $< $@

# make flash BOARD=vcu|speed PORT=/dev/ttyACM0; make flash-all PORT_VCU=... PORT_SPEED=... (speed
# board first, then the VCU). firmware/flash.sh checks avrdude, the image, the port (exists, a
# character device, not busy) and says when the board does not answer. FLASH_ATTEMPTS: avrdude's
# sync attempts (about 5 s each on a silent port).
FLASH_ATTEMPTS ?= 3
# CYCLE: the drive cycle make flash BOARD=vcu loads into the VCU's EEPROM after avrdude (the Uno's
# optiboot cannot write the EEPROM; hevlab hev monitor --load-cycle writes it through the firmware).
CYCLE ?= udds
FW_FLASH_ROLE := $(filter $(FW_ROLES),$(BOARD))
FW_LOAD_CYCLE = $(HEVLAB) hev monitor --port "$(1)" --seconds 0 --load-cycle "$(CYCLE)" || \
	{ echo "make flash: the VCU is flashed, but its drive cycle did not load (again: $(HEVLAB) hev monitor --port $(1) --seconds 0 --load-cycle $(CYCLE))" >&2; exit 1; }
.PHONY: flash-all
flash: $(if $(FW_FLASH_ROLE),$(AVRB)/$(FW_FLASH_ROLE).hex) $(if $(filter vcu,$(FW_FLASH_ROLE)),$(HEVLAB))
	@test -n "$(FW_FLASH_ROLE)" || { echo "make flash: BOARD=vcu|speed PORT=/dev/ttyACM0 (or make flash-all PORT_VCU=... PORT_SPEED=...)" >&2; exit 2; }
	@sh firmware/flash.sh $(FW_FLASH_ROLE) "$(PORT)" $(AVRB)/$(FW_FLASH_ROLE).hex $(FLASH_ATTEMPTS)
	@$(if $(filter vcu,$(FW_FLASH_ROLE)),$(call FW_LOAD_CYCLE,$(PORT)))

flash-all: $(AVRB)/speed.hex $(AVRB)/vcu.hex $(HEVLAB)
	@test -n "$(PORT_VCU)" -a -n "$(PORT_SPEED)" || { echo "make flash-all: PORT_VCU=/dev/ttyACM0 PORT_SPEED=/dev/ttyACM1 are required (one port per board)" >&2; exit 2; }
	@test "$(PORT_VCU)" != "$(PORT_SPEED)" || { echo "make flash-all: PORT_VCU and PORT_SPEED are the same port ($(PORT_VCU))" >&2; exit 2; }
	@sh firmware/flash.sh speed "$(PORT_SPEED)" $(AVRB)/speed.hex $(FLASH_ATTEMPTS)
	@sh firmware/flash.sh vcu "$(PORT_VCU)" $(AVRB)/vcu.hex $(FLASH_ATTEMPTS)
	@$(call FW_LOAD_CYCLE,$(PORT_VCU))
