# tests/datasets/: the datasets layer (reading, writing, generation), the
# public benchmark files when present, and the liegraph_generate tool.
liegraph_test(datasets_g2o_test
    SOURCES g2o_read_test.cc g2o_write_test.cc g2o_planar_test.cc
        fuzz_regression_test.cc line_reader_test.cc
    DEPS liegraph::datasets)
liegraph_test(datasets_building_blocks_test SOURCES building_blocks_test.cc
    DEPS liegraph::datasets)
liegraph_test(datasets_generate_test SOURCES generate_test.cc outliers_test.cc
    DEPS liegraph::datasets)
liegraph_test(datasets_public_files_test SOURCES public_datasets_test.cc
    DEPS liegraph::datasets)
if(TARGET liegraph_generate)
  liegraph_test(datasets_generate_tool_test SOURCES generate_tool_test.cc
      DEPS liegraph::datasets)
  target_compile_definitions(datasets_generate_tool_test PRIVATE
      LIEGRAPH_GENERATE_BINARY="$<TARGET_FILE:liegraph_generate>")
  add_dependencies(datasets_generate_tool_test liegraph_generate)
endif()
