# gmaw_sanitize(TARGET): with GMAW_SANITIZE, AddressSanitizer and
# UndefinedBehaviorSanitizer instrument the target's code. The parts and
# the tools get it; the test programs' own code (their assertions and
# fixtures) does not: instrumenting gtest's macros was two thirds of the
# sanitizer build, and what is tested, the parts, is instrumented where it
# is compiled; a suite that tests header-only code is instrumented too
# (tests/CMakeLists.txt, INSTRUMENTED). Uninstrumented code links and runs
# with the runtimes.
function(gmaw_sanitize target)
  if(GMAW_SANITIZE)
    target_compile_options(${target} PRIVATE
      -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  endif()
endfunction()

# gmaw_part(NAME [DEPENDS part...] [PUBLIC_LIBS lib...] [PRIVATE_LIBS lib...])
#
# One part of gmaw: a static library gmaw_NAME (alias gmaw::NAME) built from
# the .cc files in the calling folder's src/, with its public headers in
# include/gmaw/NAME/. DEPENDS names the parts it may include, and is the
# only way a part reaches another: docs/ARCHITECTURE.md draws the graph.
function(gmaw_part name)
  cmake_parse_arguments(PART "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  add_library(gmaw_${name} ${sources})
  add_library(gmaw::${name} ALIAS gmaw_${name})
  target_include_directories(gmaw_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set(depends "")
  foreach(part ${PART_DEPENDS})
    list(APPEND depends gmaw::${part})
  endforeach()
  target_link_libraries(gmaw_${name} PUBLIC ${depends} ${PART_PUBLIC_LIBS}
                                     PRIVATE ${PART_PRIVATE_LIBS})
  gmaw_warnings(gmaw_${name})
  gmaw_sanitize(gmaw_${name})
  install(TARGETS gmaw_${name})
endfunction()
