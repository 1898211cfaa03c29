# Triangle formation (Section 5.4) with the leader as an agent: the world, slots and spawn of
# triangle_near_slots.yaml, but the leader acts from outside (agent 0, observing Eq. 3.6, rewarded
# as in `leader`, Eq. 4.8-4.17) instead of being driven by the env's leader policy: what trains or
# deploys a learned leader together with its followers (PettingZoo: rlnav.RlnavParallelEnv, agents
# leader, follower_1, follower_2). `rlnav run` drives it with the shipped leader_sac.policy and
# the shipped formation follower (formation_sac.policy, else follower_sac.policy); the base's
# leader_policy is not used.
base: triangle_near_slots.yaml
name: triangle_leader_agent
description: Section 5.4 triangle formation, the leader an agent of its own (Eq. 3.6, 4.8-4.17)
config:
  leader_agent: true
  leader_reward:            # the leader env's reward (Table 4.6 defaults), collision at 0.10 m
    collision_distance: 0.10
