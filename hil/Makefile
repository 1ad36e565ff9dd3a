# Hardware in the loop: the firmware's AVR programs on simavr against the Python plant.
#
#   make            build/libhil.so (loaded by diffdrive.embedded.hil) and build/hil_selftest
#   make selftest   the harness on go_to_point.elf without a plant: no phantom ticks, one
#                   interrupt per edge, sleep between ticks
#   make check      deps + firmware ELFs + selftest + the short closed-loop HIL tests
#
# Needs simavr's library and headers (./install-deps.sh) and the firmware's AVR toolchain.

BUILD   ?= build
CC      ?= gcc
PYTHON  ?= $(firstword $(abspath $(wildcard ../.venv/bin/python)) python3)
FIRMWARE := ../firmware
ELF_DIR  := $(FIRMWARE)/build/avr

SIMAVR_CFLAGS := $(shell pkg-config --cflags simavr 2>/dev/null || echo -I/usr/include/simavr)
SIMAVR_LIBS   := $(shell pkg-config --libs simavr 2>/dev/null || echo -lsimavr) -lelf

# simavr's headers use GNU extensions (anonymous unions, zero-length arrays)
CFLAGS  ?= -O2 -g
CFLAGS  += -std=gnu99 -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes \
           -Wmissing-prototypes -fPIC $(SIMAVR_CFLAGS)

.PHONY: all selftest check deps elfs clean

all: $(BUILD)/libhil.so $(BUILD)/hil_selftest

$(BUILD)/libhil.so: hil.c hil.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -shared -o $@ hil.c $(SIMAVR_LIBS)

$(BUILD)/hil_selftest: hil_selftest.c hil.c hil.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ hil_selftest.c hil.c $(SIMAVR_LIBS)

deps:
	@$(FIRMWARE)/install-deps.sh
	@./install-deps.sh

elfs:
	$(MAKE) -C $(FIRMWARE) avr

selftest: $(BUILD)/hil_selftest elfs
	$(BUILD)/hil_selftest $(ELF_DIR)/go_to_point/go_to_point.elf

check: deps all selftest
	cd .. && $(PYTHON) -m pytest -q -p no:cacheprovider tests/hil

clean:
	rm -rf $(BUILD)
