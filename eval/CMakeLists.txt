# rlnav::eval — studying an env: episode records, the recorder and the records' CSV files, the
# thesis's metrics (Tables 5.1-5.5) and their JSON/markdown files, the episode runner (RunEpisode,
# which run/'s ScenarioRunner drives), the gym-contract checker (CheckEnv) and the physics
# fidelity study with its RK4 unicycle reference. Above env (io <- env <- eval <- render, tools).
rlnav_add_module(eval
  PUBLIC Eigen3::Eigen rlnav::env
  PRIVATE rlnav::io)
