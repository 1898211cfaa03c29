#include "rlnav/run/policies.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/controllers.h"
#include "rlnav/agents/trainer.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

std::string Quoted(const std::string& option, const std::string& name) {
  return option + ": '" + name + "'";
}

// The largest policy file read: the shipped ones are 0.1-0.3 MB (3 x 128 hidden units).
constexpr std::uintmax_t kMaxPolicyBytes = 64u << 20;

// A policy file's bytes.
std::string ReadBytes(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(what + ": '" + path.string() + "' is not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) {
    throw std::invalid_argument(what + ": cannot read the size of '" + path.string() +
                                "': " + ec.message());
  }
  if (size > kMaxPolicyBytes) {
    throw std::invalid_argument(what + ": '" + path.string() + "' has " + std::to_string(size) +
                                " bytes, more than the " + std::to_string(kMaxPolicyBytes >> 20) +
                                " MiB a policy file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(what + ": cannot read file '" + path.string() + "'");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The policy of a file's bytes, which must take `observation_dim` values.
std::unique_ptr<agents::ActorPolicy> ParseSized(const std::string& bytes, const std::string& name,
                                                int observation_dim, const std::string& option) {
  std::unique_ptr<agents::ActorPolicy> policy;
  try {
    policy = agents::ParsePolicy(bytes, name);
  } catch (const std::exception& e) {
    throw std::invalid_argument(Quoted(option, name) + " is not a policy file: " + e.what());
  }
  const long inputs = static_cast<long>(policy->network().input_size());
  if (inputs != observation_dim) {
    throw std::invalid_argument(Quoted(option, name) + " takes a " + std::to_string(inputs) +
                                "-value observation, the env gives " +
                                std::to_string(observation_dim));
  }
  return policy;
}

}  // namespace

bool IsControllerName(std::string_view name) {
  return name == "go-to-goal" || name == "apf" || name == "dwa" || name == "follow" ||
         name == "random";
}

PolicySource ResolvePolicySource(const std::string& name, const std::string& option) {
  if (IsControllerName(name)) return {name, std::nullopt};
  fs::path path;
  try {
    path = ResolveModelPath(name, fs::current_path(), "the current directory");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(Quoted(option, name) + " is neither one of " +
                                std::string(kControllerNames) + " nor a policy file (" + e.what() +
                                ")");
  }
  return {name, ReadBytes(path, option)};
}

NamedPolicy MakeNamedPolicy(const PolicySource& source, int observation_dim,
                            const std::string& option) {
  const std::string& name = source.name;
  if (source.bytes) return {ParseSized(*source.bytes, name, observation_dim, option), name};
  if (name == "go-to-goal") return {std::make_unique<agents::GoToGoalController>(), name};
  if (name == "apf") return {std::make_unique<agents::ApfController>(), name};
  if (name == "dwa") return {std::make_unique<agents::DwaController>(), name};
  if (name == "follow") return {std::make_unique<agents::FollowerController>(), name};
  if (name == "random") return {std::make_unique<agents::RandomPolicy>(1), name};
  throw std::invalid_argument(Quoted(option, name) + " is neither one of " +
                              std::string(kControllerNames) + " nor a policy file");
}

NamedPolicy MakeNamedPolicy(const std::string& name, int observation_dim,
                            const std::string& option) {
  return MakeNamedPolicy(ResolvePolicySource(name, option), observation_dim, option);
}

NamedPolicy BestAvailablePolicy(const EnvBase& env, int agent) {
  const EnvSpec& spec = env.spec();
  const int dim = spec.ObservationSpaceOf(agent).size();
  // A formation's leader agent observes as the leader env's robot: it takes a leader's policy.
  const bool leader_agent =
      spec.name == "formation" &&
      spec.robots[static_cast<std::size_t>(spec.AgentRobot(agent))].role == RobotRole::kLeader;
  return BestAvailablePolicy(leader_agent ? std::string_view("leader") : env.name(), dim);
}

NamedPolicy BestAvailablePolicy(std::string_view env_name, int observation_dim) {
  // A formation's followers take a shipped formation follower first, else the follower's.
  std::vector<std::string_view> prefixes{env_name};
  if (env_name == "formation") prefixes.push_back("follower");
  for (std::string_view prefix : prefixes) {
    for (const char* algorithm : {"sac", "td3", "ddpg"}) {
      std::string file(prefix);
      file += "_";
      file += algorithm;
      file += ".policy";
      const fs::path path = ModelDirectory() / file;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) continue;
      try {
        return {ParseSized(ReadBytes(path, "--policy"), file, observation_dim, "--policy"), file};
      } catch (const std::invalid_argument&) {
        continue;  // trained for another observation (e.g. another encoder): not a fit
      }
    }
  }
  if (env_name == "leader") return {std::make_unique<agents::ApfController>(), "apf"};
  if (env_name == "follower" || env_name == "formation") {
    return {std::make_unique<agents::FollowerController>(), "follow"};
  }
  return {std::make_unique<agents::GoToGoalController>(), "go-to-goal"};
}

std::vector<NamedPolicy> AgentPolicies(const EnvBase& env, std::span<const PolicySource> names,
                                       const std::string& option) {
  const int agents = env.num_agents();
  const EnvSpec& spec = env.spec();
  std::string agent_list;  // "leader 22, follower_1 26, follower_2 26"
  bool sizes_differ = false;
  for (int i = 0; i < agents; ++i) {
    if (i > 0) agent_list += ", ";
    agent_list += spec.robots[static_cast<std::size_t>(spec.AgentRobot(i))].name + " " +
                  std::to_string(spec.ObservationSpaceOf(i).size());
    sizes_differ |= spec.ObservationSpaceOf(i).size() != spec.ObservationSpaceOf(0).size();
  }
  const auto given = static_cast<int>(names.size());
  if (given > 1 && given != agents) {
    throw std::invalid_argument(
        option + ": expected one policy for every agent or one per agent (" +
        std::to_string(agents) + ": " + agent_list + "), got " + std::to_string(given));
  }
  if (given == 1 && sizes_differ && names[0].name != "default") {
    throw std::invalid_argument(option + ": the agents observe different sizes (" + agent_list +
                                "): give one " + option +
                                " per agent, in that order ('default' for an agent's own)");
  }
  std::vector<NamedPolicy> policies;
  for (int i = 0; i < agents; ++i) {
    if (given == 0 || names[static_cast<std::size_t>(given == 1 ? 0 : i)].name == "default") {
      policies.push_back(BestAvailablePolicy(env, i));
    } else {
      policies.push_back(MakeNamedPolicy(names[static_cast<std::size_t>(given == 1 ? 0 : i)],
                                         spec.ObservationSpaceOf(i).size(), option));
    }
  }
  return policies;
}

std::vector<const agents::ContactShield*> ApplyFollowerShield(const Scenario& scenario,
                                                              const EnvBase& env,
                                                              std::vector<NamedPolicy>* policies) {
  std::vector<const agents::ContactShield*> applied;
  if (!scenario.follower_shield.enabled) return applied;
  std::vector<std::unique_ptr<Policy>> inners;
  for (NamedPolicy& p : *policies)
    inners.push_back(std::move(p.policy));
  // The followers' policies move into their shields; the other entries keep theirs.
  std::vector<std::unique_ptr<agents::ContactShield>> shields =
      MakeFollowerShields(scenario, env, &inners);
  for (std::size_t i = 0; i < policies->size(); ++i) {
    NamedPolicy& p = (*policies)[i];
    if (!shields[i]) {
      p.policy = std::move(inners[i]);  // not a follower
      continue;
    }
    applied.push_back(shields[i].get());
    p.policy = std::move(shields[i]);
    p.label += " + shield";
  }
  return applied;
}

}  // namespace rlnav
