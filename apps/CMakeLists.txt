# Each tool is an options struct, a CLI11 parser and a call into a library.
# A tool's own code is its command line: -O1 is all it needs (the libraries
# keep their build type's optimisation), and CLI11's inline code at -O3
# doubled each tool's compile time; CLI11's headers are parsed once for all
# six (a precompiled header).
foreach(tool metrics sim ident design codegen pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gmaw_${tool}.cc)
    add_executable(gmaw-${tool} gmaw_${tool}.cc)
    target_link_libraries(gmaw-${tool} PRIVATE gmaw::pipeline CLI11::CLI11)
    target_compile_options(gmaw-${tool} PRIVATE -O1)
    if(NOT TARGET gmaw-metrics OR tool STREQUAL "metrics")
      target_precompile_headers(gmaw-${tool} PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>
                                                     <string> <vector>)
    else()
      target_precompile_headers(gmaw-${tool} REUSE_FROM gmaw-metrics)
    endif()
    gmaw_warnings(gmaw-${tool})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      # The false positive of cmake/GmawWarnings.cmake, as the precompiled
      # header reports it.
      target_compile_options(gmaw-${tool} PRIVATE -Wno-stringop-overflow -Wno-array-bounds)
    endif()
    install(TARGETS gmaw-${tool})
  endif()
endforeach()

# Man pages made from each tool's --help and --version (help2man), and the
# formats, installed beside the tools.
find_program(GMAW_HELP2MAN help2man)
if(GMAW_HELP2MAN)
  set(man_pages "")
  foreach(tool metrics sim ident design codegen pipeline)
    set(page ${CMAKE_CURRENT_BINARY_DIR}/man/gmaw-${tool}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      COMMAND ${GMAW_HELP2MAN} --no-info --no-discard-stderr
              --name "gmaw-${tool}, of gmaw: current control of GMAW welding power sources"
              --output ${page} $<TARGET_FILE:gmaw-${tool}>
      DEPENDS gmaw-${tool}
      COMMENT "man page of gmaw-${tool}")
    list(APPEND man_pages ${page})
  endforeach()
  add_custom_target(gmaw_man_pages ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/docs/INTERFACES.md ${PROJECT_SOURCE_DIR}/docs/ARCHITECTURE.md
              ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
