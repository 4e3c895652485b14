# Validation cases: each a scene (here pairs or impacts), a reference model or
# code, a tolerance, a label. Registered as ctest "validation.<name>", label
# "validation"; each writes its table as Markdown into the build folder.
# Long variants would get the label "slow" too and are left out of CI.
find_package(box2d 2.4 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(GSL REQUIRED)

# polydem_validation(name SOURCES files... [LIBS libs...] [ARGS args...])
function(polydem_validation name)
  cmake_parse_arguments(V "" "" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(validate_${name} ${V_SOURCES})
  target_include_directories(validate_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(validate_${name} PRIVATE polydem::polydem polydem::analysis polydem_warnings ${V_LIBS})
  add_test(NAME validation.${name} COMMAND validate_${name} ${V_ARGS} ${CMAKE_BINARY_DIR}/validation-${name}.md)
  set_tests_properties(validation.${name} PROPERTIES LABELS validation TIMEOUT 900)
endfunction()

polydem_validation(overlap_box2d SOURCES geometry/overlap_box2d.cpp LIBS box2d::box2d Boost::headers ARGS 100000)
polydem_validation(restitution_face SOURCES restitution/face_closed_form.cpp)
polydem_validation(restitution_vertex SOURCES restitution/vertex_reference.cpp LIBS GSL::gsl)
polydem_validation(restitution_extreme SOURCES restitution/extreme.cpp)
polydem_validation(restitution_oblique SOURCES restitution/oblique.cpp)
polydem_validation(haff SOURCES cooling/haff.cpp LIBS GSL::gsl)
polydem_validation(haff_cost SOURCES cooling/haff_cost.cpp LIBS GSL::gsl)
set_tests_properties(validation.haff_cost PROPERTIES LABELS "validation;slow" TIMEOUT 7200)
polydem_validation(viscoelastic SOURCES cooling/viscoelastic.cpp LIBS GSL::gsl)
polydem_validation(rotation SOURCES cooling/rotation.cpp LIBS GSL::gsl)

polydem_validation(paper_rectangles SOURCES cooling/paper_rectangles.cpp LIBS GSL::gsl)
polydem_validation(activity SOURCES cooling/activity.cpp LIBS polydem::scene)

# The validation report, docs/VALIDATION_REPORT.md: written from the tables of
# the last ctest -L validation -LE slow by the target validation_report, and
# checked against them (timing columns aside) by validation.report_in_step,
# which runs after the cases.
set(validation_report ${PROJECT_SOURCE_DIR}/docs/VALIDATION_REPORT.md)
add_custom_target(validation_report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report.sh collect ${CMAKE_BINARY_DIR} ${validation_report}
  COMMENT "Collecting the validation tables into docs/VALIDATION_REPORT.md")
add_test(NAME validation.report_in_step
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report.sh check ${CMAKE_BINARY_DIR} ${validation_report})
set_tests_properties(validation.report_in_step PROPERTIES LABELS validation TIMEOUT 60
  DEPENDS "validation.overlap_box2d;validation.restitution_face;validation.restitution_vertex;validation.restitution_oblique;validation.restitution_extreme;validation.haff;validation.viscoelastic;validation.rotation;validation.paper_rectangles;validation.activity")
