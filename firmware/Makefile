# The shoe firmware (seed section 5.2): one ELF and one .hex per protocol and baud rate of
# seed Table 5.1, since the rate is fixed at build time. Output in $(OUT):
#   shoe-binary-BAUD.elf/.hex   the binary protocol (docs/formats.md, the shoes)
#   shoe-ascii-BAUD.elf/.hex    the legacy `v0 v1 v2 v3\n` lines
OUT      ?= build
MCU      := atmega328p
F_CPU    := 16000000UL
BAUDS    := 9600 19200 38400 57600 115200
CC       := avr-gcc
OBJCOPY  := avr-objcopy
# avr_mcu_section.h (simavr's ELF tag) lives with simavr's headers; searched last so that
# it never shadows avr-libc's own <avr/...> headers. Optional: shoe.c builds without it.
SIMAVR_INC := $(patsubst -I%,%,$(filter -I%,$(shell pkg-config --cflags simavr 2>/dev/null)))
CFLAGS   := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -std=gnu99 -Os -Wall -Wextra -Werror \
            -I../dsp/include $(addprefix -idirafter ,$(SIMAVR_INC))
# simavr reads the tag from a section of its own, placed out of the chip's address space.
LDFLAGS  := -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000

ELFS := $(foreach b,$(BAUDS),$(OUT)/shoe-binary-$(b).elf $(OUT)/shoe-ascii-$(b).elf)
HEXS := $(ELFS:.elf=.hex)

.PHONY: all clean
all: $(ELFS) $(HEXS)

$(OUT)/shoe-binary-%.elf: shoe.c ../dsp/include/niw/fsr/wire.h Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DBAUD=$*UL -DNIW_ASCII=0 -o $@ shoe.c $(LDFLAGS)

$(OUT)/shoe-ascii-%.elf: shoe.c ../dsp/include/niw/fsr/wire.h Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DBAUD=$*UL -DNIW_ASCII=1 -o $@ shoe.c $(LDFLAGS)

# Only what a programmer flashes: the simavr tag section stays in the ELF.
$(OUT)/%.hex: $(OUT)/%.elf
	$(OBJCOPY) -O ihex -j .text -j .data $< $@

clean:
	rm -f $(ELFS) $(HEXS)
