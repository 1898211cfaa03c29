# Every fuzz target, fuzz/NAME.cpp, and the libraries it links: the one list that both of its builds
# read, the libFuzzer targets of fuzz/CMakeLists.txt (the fuzz preset) and their replays over the
# seeds and regressions in tests/fuzz/CMakeLists.txt (the other presets). The file that includes
# this one first defines rlnav_fuzz_target(NAME LIBS lib... [MAX_LEN bytes] [RSS_LIMIT_MB mb]) to
# make the target its way (fuzz/CMakeLists.txt describes MAX_LEN and RSS_LIMIT_MB).
rlnav_fuzz_target(scenario_yaml_fuzz LIBS rlnav::scenarios)
rlnav_fuzz_target(world_yaml_fuzz LIBS rlnav::scenarios)
rlnav_fuzz_target(actions_csv_fuzz LIBS rlnav_tool_inputs rlnav::scenarios)
rlnav_fuzz_target(starts_fuzz LIBS rlnav_tool_inputs rlnav::scenarios)
rlnav_fuzz_target(episode_record_fuzz LIBS rlnav::eval rlnav::io)
rlnav_fuzz_target(training_log_fuzz LIBS rlnav::render)
# A 64 KiB input may hold up to 64 MiB of image rows (deflate's 1032:1), which the target decodes,
# encodes and decodes again under AddressSanitizer: 427 MB at the peak of a 90 s run.
rlnav_fuzz_target(png_fuzz LIBS rlnav::render rlnav::io RSS_LIMIT_MB 1024)
rlnav_fuzz_target(policy_fuzz LIBS rlnav::agents)
rlnav_fuzz_target(rlnn_fuzz LIBS rlnav::encoder rlnav::nn)
# Each input builds two SAC trainers (replay buffers, networks, Adam states) and resumes twice; the
# step target builds four envs with an LSTM encoder and a SAC leader: both keep the 2 GB limit.
rlnav_fuzz_target(checkpoint_fuzz LIBS rlnav::agents rlnav::env rlnav::io RSS_LIMIT_MB 2048)
# A byte is an action component: 400 bytes are up to 200 steps of a single-agent env.
rlnav_fuzz_target(step_fuzz LIBS rlnav::scenarios rlnav::env MAX_LEN 400 RSS_LIMIT_MB 2048)
