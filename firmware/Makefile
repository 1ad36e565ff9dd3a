# diffdrive firmware: host tests, AVR builds and their size budget. (Python compiles the same
# core into its extension diffdrive.embedded._ddc when the package is installed.)
#
#   make host-test   core + tests with gcc -std=c99 -Wall -Wextra -Werror -pedantic,
#                    once plain and once with -fsanitize=address,undefined
#   make avr         every example for the ATmega328P at 16 MHz, Arduino core included
#   make budget      flash and SRAM per example; fails above 24 KB flash or 1.375 KB static
#                    SRAM (1.75 KB less a stack reserve)
#   make arduino     every example with Debian's arduino-builder for the Uno and the Nano,
#                    as the IDE builds them from the installed library (the dist folder);
#                    fails on any warning from the library's or a sketch's own files, and
#                    checks that an unsupported board stops at the library's #error
#   make hex         build/hex/<board>/<example>.hex for each example (from `make arduino`)
#   make dist        build/diffdrive-<version>.zip: the library at the zip's root, for the
#                    IDE's Sketch > Include Library > Add .ZIP Library
#   make upload EXAMPLE=go_to_point PORT=/dev/ttyACM0 [BOARD=uno|nano]
#                    flash an example's hex with avrdude over the bootloader (not in CI)
#   make check       host-test + avr + budget + arduino

BUILD     ?= build
CC        ?= gcc
PYTHON    ?= python3

CORE_SRC  := $(sort $(wildcard src/ddc_*.c))
LINK_SRC  := src/link/ddc_link.c
CORE_HDR  := $(wildcard src/*.h src/link/*.h src/mavlink/*.h src/mavlink/*/*.h)
TEST_SRC  := $(sort $(wildcard tests/*.c))
TEST_HDR  := $(wildcard tests/*.h tests/vectors/*.h)

HOST_CFLAGS := -std=c99 -Wall -Wextra -Werror -pedantic -Wshadow -Wdouble-promotion \
               -Wstrict-prototypes -Wmissing-prototypes -O2 -g -Isrc -Itests
SAN_FLAGS   := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

# ---- AVR -------------------------------------------------------------------------------
ARDUINO_AVR ?= /usr/share/arduino/hardware/arduino/avr
ARDUINO_CORE := $(ARDUINO_AVR)/cores/arduino
ARDUINO_VARIANT := $(ARDUINO_AVR)/variants/standard
AVR_CC   := avr-gcc
AVR_CXX  := avr-g++
AVR_AR   := avr-gcc-ar
AVR_SIZE := avr-size
MCU      := atmega328p
F_CPU    := 16000000UL
EXAMPLES := $(notdir $(patsubst %/,%,$(dir $(wildcard examples/*/*.ino))))

AVR_COMMON := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DARDUINO=10819 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR \
              -Os -g -ffunction-sections -fdata-sections -flto -Wall -Wextra \
              -I$(ARDUINO_CORE) -I$(ARDUINO_VARIANT) -Isrc
# gcc-avr 5.4 does not define DECIMAL_DIG, which the Arduino core's C++ headers use
AVR_CFLAGS   := $(AVR_COMMON) -std=gnu11 -Werror
AVR_CXXFLAGS := $(AVR_COMMON) -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics \
                -DDECIMAL_DIG=__DECIMAL_DIG__
AVR_LDFLAGS  := -mmcu=$(MCU) -Os -flto -fuse-linker-plugin -Wl,--gc-sections

AVR_DIR       := $(BUILD)/avr
CORE_C_SRC    := $(wildcard $(ARDUINO_CORE)/*.c)
CORE_CXX_SRC  := $(wildcard $(ARDUINO_CORE)/*.cpp)
CORE_S_SRC    := $(wildcard $(ARDUINO_CORE)/*.S)
CORE_OBJ      := $(patsubst $(ARDUINO_CORE)/%,$(AVR_DIR)/arduino/%.o,$(CORE_C_SRC) $(CORE_CXX_SRC) $(CORE_S_SRC))
LIB_SRC       := $(CORE_SRC) $(LINK_SRC) $(wildcard src/port/*.c)
LIB_OBJ       := $(patsubst %,$(AVR_DIR)/lib/%.o,$(LIB_SRC))
ELFS          := $(foreach e,$(EXAMPLES),$(AVR_DIR)/$(e)/$(e).elf)

.SECONDARY:

.PHONY: all host-test host-plain host-san avr budget check vectors clean dist arduino \
        hex upload

all: check

check: host-test avr budget arduino

# ---- host tests ------------------------------------------------------------------------
host-test: host-plain host-san

host-plain: $(BUILD)/host/test_ddc
	$<

host-san: $(BUILD)/host-san/test_ddc
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $<

$(BUILD)/host/test_ddc: $(CORE_SRC) $(LINK_SRC) $(TEST_SRC) $(CORE_HDR) $(TEST_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -o $@ $(CORE_SRC) $(LINK_SRC) $(TEST_SRC) -lm

$(BUILD)/host-san/test_ddc: $(CORE_SRC) $(LINK_SRC) $(TEST_SRC) $(CORE_HDR) $(TEST_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN_FLAGS) -o $@ $(CORE_SRC) $(LINK_SRC) $(TEST_SRC) -lm

# Regenerate the golden vectors from the Python implementations (needs the package).
vectors:
	$(PYTHON) ../tools/gen_vectors.py

# ---- AVR builds --------------------------------------------------------------------------
avr: $(ELFS)

$(AVR_DIR)/arduino/%.c.o: $(ARDUINO_CORE)/%.c
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_COMMON) -std=gnu11 -w -c $< -o $@

$(AVR_DIR)/arduino/%.cpp.o: $(ARDUINO_CORE)/%.cpp
	@mkdir -p $(@D)
	$(AVR_CXX) $(AVR_CXXFLAGS) -w -c $< -o $@

$(AVR_DIR)/arduino/%.S.o: $(ARDUINO_CORE)/%.S
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_COMMON) -x assembler-with-cpp -c $< -o $@

# The Arduino core goes into an archive, as the IDE does, so only what a sketch uses
# (and no unused interrupt vector) is linked.
$(AVR_DIR)/core.a: $(CORE_OBJ)
	rm -f $@
	$(AVR_AR) rcs $@ $^

$(AVR_DIR)/lib/%.o: % $(CORE_HDR) $(wildcard src/port/*.h)
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_CFLAGS) -c $< -o $@

$(AVR_DIR)/%.ino.o: examples/%.ino $(CORE_HDR) $(wildcard src/port/*.h)
	@mkdir -p $(@D)
	$(AVR_CXX) $(AVR_CXXFLAGS) -Werror -x c++ -include Arduino.h -c $< -o $@

# examples/<name>/<name>.ino -> build/avr/<name>/<name>.elf
$(AVR_DIR)/%.elf: $(AVR_DIR)/%.ino.o $(LIB_OBJ) $(AVR_DIR)/core.a
	$(AVR_CC) $(AVR_LDFLAGS) -o $@ $< $(LIB_OBJ) $(AVR_DIR)/core.a -lm

# 24 KB of flash; 1.75 KB of RAM for the static data and the stack together: the static
# data may take 1.75 KB less a 384-byte stack reserve (the deepest stack measured in the
# HIL, tests/hil/test_faults.py::test_memory_fits_the_budget, is about 250 B, and that test
# checks static + measured peak <= 1792 B on the emulated board)
budget: avr
	$(PYTHON) ../tools/avr_size.py --flash-max 24576 --sram-max 1408 $(ELFS)

# ---- the library as a user installs it -------------------------------------------------
VERSION   := $(shell sed -n 's/^version=//p' library.properties)
DIST_DIR  := $(BUILD)/dist/diffdrive
DIST_ZIP  := $(BUILD)/diffdrive-$(VERSION).zip
DIST_FILES := library.properties README.md $(wildcard src/*.h src/*.c src/port/*.c) \
              $(wildcard src/link/*.h src/link/*.c src/mavlink/*.h src/mavlink/*/*.h) \
              $(wildcard examples/*/*.ino)

# The folder that "Add .ZIP Library" unpacks into libraries/: library.properties, src/,
# examples/ and the README; no build files, host tests or scripts.
$(DIST_DIR)/.stamp: $(DIST_FILES)
	rm -rf $(DIST_DIR)
	mkdir -p $(DIST_DIR)
	for f in $(DIST_FILES); do mkdir -p $(DIST_DIR)/$$(dirname $$f) && cp $$f $(DIST_DIR)/$$f; done
	touch $@

dist: $(DIST_ZIP)

$(DIST_ZIP): $(DIST_DIR)/.stamp
	rm -f $@
	cd $(BUILD)/dist && $(PYTHON) -c "import sys, zipfile, pathlib; \
	z = zipfile.ZipFile(sys.argv[1], 'w', zipfile.ZIP_DEFLATED); \
	[z.write(p) for p in sorted(pathlib.Path('diffdrive').rglob('*')) if p.name != '.stamp']" \
	$(abspath $@)
	@echo "wrote $@"

ARDUINO_BOARDS := uno nano
FQBN_uno  := arduino:avr:uno
FQBN_nano := arduino:avr:nano:cpu=atmega328
# an ATmega2560 board: the library must refuse it with its own #error
FQBN_unsupported := arduino:avr:mega:cpu=atmega2560
ARDUINO_DIR := $(BUILD)/arduino
HEX_DIR     := $(BUILD)/hex

arduino: $(DIST_DIR)/.stamp
	@for b in $(ARDUINO_BOARDS); do \
	    case $$b in uno) fqbn='$(FQBN_uno)';; nano) fqbn='$(FQBN_nano)';; esac; \
	    for e in $(EXAMPLES); do \
	        sh scripts/arduino-compile.sh $(DIST_DIR) $$e $$fqbn $(ARDUINO_DIR)/$$b/$$e || exit 1; \
	        mkdir -p $(HEX_DIR)/$$b && cp $(ARDUINO_DIR)/$$b/$$e/$$e.ino.hex $(HEX_DIR)/$$b/$$e.hex; \
	    done; \
	done
	@if sh scripts/arduino-compile.sh $(DIST_DIR) go_to_point '$(FQBN_unsupported)' \
	        $(ARDUINO_DIR)/unsupported >/dev/null 2>&1; then \
	    echo "the library built for $(FQBN_unsupported): the board check is missing" >&2; exit 1; \
	elif ! grep -q 'error: #error "diffdrive: the port supports only ATmega328P' \
	        $(ARDUINO_DIR)/unsupported/build.log; then \
	    cat $(ARDUINO_DIR)/unsupported/build.log >&2; \
	    echo "$(FQBN_unsupported) failed without the library's #error" >&2; exit 1; \
	else echo "$(FQBN_unsupported): refused by the library's #error, as it should be"; fi

hex: arduino

# Upload over the Arduino bootloader (optiboot on the Uno at 115200 Bd; the Nano's at 57600
# on the old bootloader, 115200 on the new one: BAUD=115200). Not run in CI.
BOARD ?= uno
BAUD_uno  := 115200
BAUD_nano := 57600
BAUD ?= $(BAUD_$(BOARD))
upload: hex
	@test -n "$(EXAMPLE)" || { echo "say which: make upload EXAMPLE=go_to_point PORT=/dev/ttyACM0" >&2; exit 2; }
	@test -n "$(PORT)" || { echo "say where: make upload EXAMPLE=$(EXAMPLE) PORT=/dev/ttyACM0" >&2; exit 2; }
	@test -f $(HEX_DIR)/$(BOARD)/$(EXAMPLE).hex || { echo "no example $(EXAMPLE) for $(BOARD) (examples: $(EXAMPLES); boards: $(ARDUINO_BOARDS))" >&2; exit 2; }
	avrdude -p atmega328p -c arduino -P $(PORT) -b $(BAUD) -D -U flash:w:$(HEX_DIR)/$(BOARD)/$(EXAMPLE).hex:i

clean:
	rm -rf $(BUILD)
