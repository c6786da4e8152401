# Native (gcc) builds of the same C that becomes public/wasm/ebike.wasm.
# -ffp-contract=off keeps gcc from fusing multiply-adds, so native and wasm
# round every operation alike.
CC ?= gcc
CFLAGS ?= -O2 -std=c11 -Wall -Wextra -Werror -ffp-contract=off
B := build
CORE := plant.c
HDRS := plant.h detmath.h

all: $(B)/plant_host $(B)/test_plant $(B)/bench_plant

$(B):
	mkdir -p $(B)

$(B)/plant_host: host/plant_host.c $(CORE) $(HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/plant_host.c $(CORE) -lm

$(B)/test_plant: ../tests/native/test_plant.c $(CORE) $(HDRS) | $(B)
	$(CC) $(CFLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -I. -o $@ ../tests/native/test_plant.c $(CORE) -lm

$(B)/bench_plant: host/bench_plant.c $(CORE) $(HDRS) | $(B)
	$(CC) $(CFLAGS) -o $@ host/bench_plant.c $(CORE) -lm

test: $(B)/test_plant $(B)/plant_host
	./$(B)/test_plant

bench: $(B)/bench_plant

clean:
	rm -rf $(B)

.PHONY: all test bench clean
