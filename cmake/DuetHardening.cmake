# Build options for the hardening checks (docs/reliability.md). Included from the top-level
# CMakeLists.txt before duet's own targets are added, so the flags reach duet's libraries,
# executable and tests, and not the prebuilt Debian libraries they link (Simbody, urdfdom,
# yaml-cpp), which stay uninstrumented.
#
#   -DDUET_SANITIZE=address,undefined   ASan + UBSan (any list -fsanitize= takes); UBSan
#                                       reports abort (-fno-sanitize-recover), so a report
#                                       fails the test or command that met it.
#   -DDUET_FUZZ=ON                      libFuzzer harnesses under tests/fuzz/ (clang only);
#                                       duet's code gets fuzzer coverage plus ASan + UBSan.

set(DUET_SANITIZE "" CACHE STRING "Sanitizers for duet's own targets, e.g. address,undefined")
option(DUET_FUZZ "Build the libFuzzer harnesses under tests/fuzz (clang only)" OFF)

# Frame pointers give whole stacks in reports at -O1/-O2; -g gives file:line.
set(duet_instrument_flags "")
if(DUET_SANITIZE)
  list(APPEND duet_instrument_flags -fsanitize=${DUET_SANITIZE})
endif()
if(DUET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DUET_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for every duet object; only the harnesses link libFuzzer's main.
  list(APPEND duet_instrument_flags -fsanitize=fuzzer-no-link)
  if(NOT DUET_SANITIZE)
    list(APPEND duet_instrument_flags -fsanitize=address,undefined)
  endif()
endif()
if(duet_instrument_flags)
  list(APPEND duet_instrument_flags -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_compile_options(${duet_instrument_flags})
  add_link_options(${duet_instrument_flags})
  message(STATUS "duet: instrumented build: ${duet_instrument_flags}")
endif()
