# rlnav::encoder — the collision dataset of SPEC §6 (labelled with the env's own EdgeSensor), the
# LSTM encoder's supervised training, and the frozen encoder that implements
# rlnav::ObservationEncoder for the envs.
rlnav_add_module(encoder
  PUBLIC rlnav::env rlnav::nn)
