# Native (gcc) builds of the same C that becomes public/wasm/ebike.wasm.
# -ffp-contract=off keeps gcc from fusing multiply-adds, so native and wasm
# round every operation alike.
CC ?= gcc
CFLAGS ?= -O2 -std=c11 -Wall -Wextra -Werror -ffp-contract=off
B := build
# The plant: the dispatcher, the thesis model, the road model (road.c and one road_*.c per
# element, picked up by the wildcard), and the units both models share.
CORE := plant.c thesis.c grade.c road.c $(sort $(wildcard road_*.c))
HDRS := plant.h detmath.h thesis.h grade.h hybrid.h road.h $(sort $(wildcard road_*.h))
CHECK_H := ../tests/native/check.h
# The road model's own tests (ROAD writes ../tests/native/test_road.c); built and run once it exists.
TEST_ROAD := $(wildcard ../tests/native/test_road.c)
TEST_ROAD_BIN := $(if $(TEST_ROAD),$(B)/test_road)

FW := firmware.c actuator.c
FW_HDRS := firmware.h actuator.h
LOOP := actuatorLoop.c $(FW)
LOOP_HDRS := actuatorLoop.h $(FW_HDRS)
PROTO := protocol.c
PROTO_HDRS := protocol.h
# The board (firmware, actuator, EB1) and the rig that steps it with the plant.
BOARD := board.c rig.c $(PROTO) $(FW) $(CORE)
BOARD_HDRS := board.h rig.h $(PROTO_HDRS) $(FW_HDRS) $(HDRS)

all: $(B)/test_hybrid $(B)/test_grade $(B)/plant_host $(B)/test_plant $(B)/bench_plant $(B)/test_firmware $(B)/test_actuator_loop $(B)/loop_host $(B)/test_protocol

$(B):
	mkdir -p $(B)

$(B)/plant_host: host/plant_host.c host/plant_commands.h $(CORE) $(HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/plant_host.c $(CORE) -lm

# The shared Dormand–Prince integrator with event location (hybrid.h), against closed forms.
$(B)/test_hybrid: ../tests/native/test_hybrid.c hybrid.h detmath.h $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_hybrid.c -lm

# Distance tables (grade.c): segments, hinted lookups, validation.
$(B)/test_grade: ../tests/native/test_grade.c grade.c grade.h detmath.h $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_grade.c grade.c -lm

$(B)/test_plant: ../tests/native/test_plant.c $(CORE) $(HDRS) $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_plant.c $(CORE) -lm

# The PIC firmware logic and the CVT actuator it positions, closed loop.
$(B)/test_firmware: ../tests/native/test_firmware.c $(FW) $(FW_HDRS) $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_firmware.c $(FW) -lm

# The same closed loop as a library (actuatorLoop.c), shared with the wasm build.
$(B)/test_actuator_loop: ../tests/native/test_actuator_loop.c $(LOOP) $(LOOP_HDRS) $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_actuator_loop.c $(LOOP) -lm

$(B)/loop_host: host/loop_host.c $(LOOP) $(LOOP_HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/loop_host.c $(LOOP) -lm

$(B)/bench_plant: host/bench_plant.c host/bench_road_setup.h $(BOARD) $(BOARD_HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/bench_plant.c $(BOARD) -lm

# Performance curves (road_steady.c).
$(B)/test_road_steady: ../tests/native/test_road_steady.c $(CORE) $(HDRS) $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_road_steady.c $(CORE) -lm

all: $(B)/test_road_steady

ifneq ($(TEST_ROAD),)
$(B)/test_road: $(TEST_ROAD) $(CORE) $(HDRS) $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ $(TEST_ROAD) $(CORE) -lm

all: $(B)/test_road
endif

# Serial protocols EB1/EB2, board side (docs/serial-protocol.md); the test reads both golden fixtures.
$(B)/test_protocol: ../tests/native/test_protocol.c $(PROTO) $(PROTO_HDRS) $(CHECK_H) ../tests/fixtures/serial/golden.txt ../tests/fixtures/serial/eb2-golden.txt | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_protocol.c $(PROTO)

test: $(B)/test_hybrid $(B)/test_grade $(B)/test_plant $(B)/plant_host $(B)/test_firmware $(B)/test_actuator_loop $(B)/loop_host $(B)/test_protocol $(TEST_ROAD_BIN) $(B)/test_road_steady
	./$(B)/test_hybrid
	./$(B)/test_grade
	./$(B)/test_plant
	./$(B)/test_firmware
	./$(B)/test_actuator_loop
	./$(B)/test_protocol ../tests/fixtures/serial/golden.txt ../tests/fixtures/serial/eb2-golden.txt
	$(if $(TEST_ROAD),./$(B)/test_road)
	./$(B)/test_road_steady

# The board (firmware, actuator, EB1) and the rig that steps it with the plant; vboard puts
# the two on a serial device. rig_host prints a rig run for the native-vs-wasm golden test.

all: $(B)/test_board $(B)/vboard $(B)/rig_host

$(B)/test_board: ../tests/native/test_board.c $(BOARD) actuatorLoop.c $(BOARD_HDRS) actuatorLoop.h $(CHECK_H) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_board.c $(BOARD) actuatorLoop.c -lm

$(B)/vboard: host/vboard.c $(BOARD) $(BOARD_HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/vboard.c $(BOARD) -lm

$(B)/rig_host: host/rig_host.c host/plant_commands.h $(BOARD) $(BOARD_HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/rig_host.c $(BOARD) -lm

test: test-board
test-board: $(B)/test_board $(B)/vboard $(B)/rig_host
	./$(B)/test_board

.PHONY: test-board

bench: $(B)/bench_plant

# The bench ride's accuracy over the whole ride (worst and mean of the 100 s checks) and its
# instruction count: how integrator changes are judged (docs/model.md).
$(B)/road_checks: host/road_checks.c host/bench_road_setup.h $(CORE) $(HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/road_checks.c $(CORE) -lm

all: $(B)/road_checks

road-checks: $(B)/road_checks
	./$(B)/road_checks ../tests/fixtures/road/test-drive-1.txt $(or $(RTOL),3e-5) $(or $(VERBOSE),0)

road-callgrind: $(B)/road_checks
	valgrind --tool=callgrind --toggle-collect=plant_reset --toggle-collect=plant_advance_adaptive --callgrind-out-file=$(B)/callgrind.road ./$(B)/road_checks \
	  ../tests/fixtures/road/test-drive-1.txt $(or $(RTOL),3e-5) 2 2>&1 | grep -E "rtol|refs"

clean:
	rm -rf $(B)

.PHONY: all test bench clean road-checks road-callgrind
