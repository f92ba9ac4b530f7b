#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang with ASan and UBSan) into build-fuzz/ and runs
# each for SECONDS (first argument, else $GAITLAB_FUZZ_SECONDS, else 60) over a copy of its seed
# corpus, so the repository's corpus is never written. Exits non-zero when any target reports a
# crash, a leak, a sanitizer error, a failed property, a hang (-timeout) or an out-of-memory; the
# input that did it is left in build-fuzz/artifacts/<target>/.
# Reproduce one: build-fuzz/<target> build-fuzz/artifacts/<target>/crash-...
# The mutation sequence is seeded ($GAITLAB_FUZZ_SEED, default 1), so one build explores the same
# inputs in the same order on every run (a slower machine gets less far in the same time); a code
# change alters the coverage feedback and so the inputs tried. GAITLAB_FUZZ_SEED=0 (libFuzzer
# picks a seed) is for hunting.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${GAITLAB_FUZZ_SECONDS:-60}}"
seed="${GAITLAB_FUZZ_SEED:-1}"
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: GAITLAB_FUZZ_SEED must be a non-negative integer, got '$seed'" >&2; exit 2; }
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2; }
cxx="${GAITLAB_FUZZ_CXX:-clang++-14}"
command -v "$cxx" >/dev/null || cxx=clang++
command -v "$cxx" >/dev/null || { echo "fuzz.sh: no clang++ (bash tools/setup.sh installs it)" >&2; exit 2; }
werror=OFF; [ "${CI:-}" = "true" ] && werror=ON
launcher=(); command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The compiler is fixed when the build directory is first configured (changing it wipes the cache).
compiler=(); [ -f build-fuzz/CMakeCache.txt ] || compiler=(-DCMAKE_CXX_COMPILER="$cxx")
cmake -S . -B build-fuzz -DGAITLAB_FUZZ=ON "${compiler[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGAITLAB_WERROR="${GAITLAB_WERROR:-$werror}" "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_targets

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
failed=()
targets=(csv_fuzz space_fuzz params_fuzz checkpoint_fuzz replay_fuzz names_fuzz)
for target in "${targets[@]}"; do
  work="build-fuzz/corpus/$target" artifacts="build-fuzz/artifacts/$target/"
  rm -rf "$work" "$artifacts" && mkdir -p "$work" "$artifacts"
  cp tests/fuzz/corpus/"$target"/* "$work"/
  case "$target" in
    csv_fuzz | names_fuzz) dict=tests/fuzz/csv.dict ;;
    replay_fuzz) dict=tests/fuzz/html.dict ;;
    *) dict=tests/fuzz/toml.dict ;;
  esac
  log="build-fuzz/$target.log"
  echo "fuzz: $target for ${seconds}s"
  if build-fuzz/"$target" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -dict="$dict" -artifact_prefix="$artifacts" -print_final_stats=1 "$work" >"$log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$log" | tr '\n' ' '; echo
  else
    failed+=("$target")
    tail -n 60 "$log"
    echo "fuzz: $target FAILED (log $log; input in $artifacts)"
  fi
done
echo "fuzz: each target ran ${seconds}s${failed:+; failed: ${failed[*]}}"
echo "fuzz: $((${#targets[@]} - ${#failed[@]})) passed, ${#failed[@]} failed"
((${#failed[@]} == 0))
