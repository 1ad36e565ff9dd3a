# diffdrive firmware: host tests, AVR builds and their size budget. (Python compiles the same
# core into its extension diffdrive.embedded._ddc when the package is installed.)
#
#   make host-test   core + tests with gcc -std=c99 -Wall -Wextra -Werror -pedantic,
#                    once plain and once with -fsanitize=address,undefined
#   make avr         every example for the ATmega328P at 16 MHz, Arduino core included
#   make budget      flash and SRAM per example; fails above 16384 B flash or 1024 B SRAM
#   make check       host-test + avr + budget

BUILD     ?= build
CC        ?= gcc
PYTHON    ?= python3

CORE_SRC  := $(sort $(wildcard src/ddc_*.c))
CORE_HDR  := $(wildcard src/*.h)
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
              -I$(ARDUINO_CORE) -I$(ARDUINO_VARIANT) -Isrc -Isrc/port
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
LIB_SRC       := $(CORE_SRC) $(wildcard src/port/*.c)
LIB_OBJ       := $(patsubst %,$(AVR_DIR)/lib/%.o,$(LIB_SRC))
ELFS          := $(foreach e,$(EXAMPLES),$(AVR_DIR)/$(e)/$(e).elf)

.SECONDARY:

.PHONY: all host-test host-plain host-san avr budget check vectors clean

all: check

check: host-test avr budget

# ---- host tests ------------------------------------------------------------------------
host-test: host-plain host-san

host-plain: $(BUILD)/host/test_ddc
	$<

host-san: $(BUILD)/host-san/test_ddc
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $<

$(BUILD)/host/test_ddc: $(CORE_SRC) $(TEST_SRC) $(CORE_HDR) $(TEST_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -o $@ $(CORE_SRC) $(TEST_SRC) -lm

$(BUILD)/host-san/test_ddc: $(CORE_SRC) $(TEST_SRC) $(CORE_HDR) $(TEST_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN_FLAGS) -o $@ $(CORE_SRC) $(TEST_SRC) -lm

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

budget: avr
	$(PYTHON) ../tools/avr_size.py --flash-max 16384 --sram-max 1024 $(ELFS)

clean:
	rm -rf $(BUILD)
