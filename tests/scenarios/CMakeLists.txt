rlnav_add_test(scenarios_yaml_node_test SOURCES yaml_node_test.cpp LIBS rlnav::scenario_files)
rlnav_add_test(scenarios_world_yaml_test SOURCES world_yaml_test.cpp LIBS rlnav::scenario_files)
# Loading and validating without the agents, the encoder and the networks: only rlnav::scenario_files.
rlnav_add_test(scenarios_scenario_files_test SOURCES scenario_files_test.cpp LIBS rlnav::scenario_files)
# Every scenario file builds its env and passes CheckEnv (rlnav::eval).
rlnav_add_test(scenarios_scenario_test SOURCES scenario_test.cpp LIBS rlnav::scenarios rlnav::eval)
# docs/scenarios.md's key tables against the schemas.
rlnav_add_test(scenarios_scenario_docs_test SOURCES scenario_docs_test.cpp
               LIBS rlnav::scenario_files rlnav::encoder)
# Build and BuildTrainingEnv (scenarios/src/builders.cpp).
rlnav_add_test(scenarios_builders_test SOURCES builders_test.cpp LIBS rlnav::scenarios)
# ScenarioWarnings and the loader's printing of them (scenarios/src/warnings.cpp).
rlnav_add_test(scenarios_warnings_test SOURCES warnings_test.cpp LIBS rlnav::scenarios)
