# Collects the validations' Markdown tables (build/validation-*.md, written
# by ctest -L validation) into one report, build/VALIDATION.md; the figures
# they reference sit beside it.
#   cmake -DBUILD_DIR=build -P validation/report.cmake
file(GLOB parts "${BUILD_DIR}/validation-*.md")
list(SORT parts)
if(NOT parts)
  message(FATAL_ERROR "no validation results in ${BUILD_DIR}: run ctest --test-dir ${BUILD_DIR} -L validation first")
endif()
string(TIMESTAMP now "%Y-%m-%d %H:%M UTC" UTC)
set(text "# polydem validation report\n\nGenerated ${now} from ${BUILD_DIR}. Each section is one ctest case (label validation): expected against measured values with their tolerances, wall times and particle-steps.\n\n")
foreach(p IN LISTS parts)
  file(READ "${p}" body)
  string(APPEND text "${body}\n")
endforeach()
file(WRITE "${BUILD_DIR}/VALIDATION.md" "${text}")
list(LENGTH parts n)
message(STATUS "wrote ${BUILD_DIR}/VALIDATION.md (${n} validations)")
