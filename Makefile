# Thin front for CMake presets. Every target installs or builds what it needs.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: all deps configure build test test-asan sim bench format clean

all: build

deps:
	@bash scripts/deps.sh

$(BUILD_DIR)/build.ninja: CMakeLists.txt CMakePresets.json | deps
	cmake --preset $(PRESET)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# Unit tests under AddressSanitizer and UBSan. libfastrtps 2.9 itself frees a
# StatisticsWriterImpl through a base pointer of another size (seen in
# RTPSWriter::~RTPSWriter); that one check is off so ours stay on.
ASAN_ENV := ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
test-asan: deps
	$(MAKE) --no-print-directory PRESET=asan configure
	cmake --build --preset asan -j $(JOBS)
	cd build/asan && $(ASAN_ENV) ctest --output-on-failure -j $(JOBS) -L unit $(CTEST_ARGS)

sim: build
	@bash scripts/sim.sh $(BUILD_DIR)

bench: build
	@bash bench/run.sh $(BUILD_DIR)

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf build
