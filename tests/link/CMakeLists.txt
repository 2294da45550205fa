st_add_test(link_protocol_test
  SOURCES protocol_test.cpp protocol_property_test.cpp serial_framing_test.cpp
          protocol_spec_test.cpp dbc_test.cpp protocol_doc_test.cpp
  DEPS st::protocol LABELS unit)
target_compile_definitions(link_protocol_test PRIVATE
  STEREOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(protocol_docgen protocol_docgen.cpp)
target_link_libraries(protocol_docgen PRIVATE st::protocol stereotrack_build_flags)
