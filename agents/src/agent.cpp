#include "rlnav/agents/agent.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "internal.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"
#include "rlnav/nn/dense.h"

namespace rlnav::agents {
namespace internal {

Net MakeNetwork(int in, const std::vector<int>& hidden, int out, nn::Activation output, bool glorot,
                std::mt19937_64& rng) {
  std::vector<nn::Index> sizes;
  sizes.push_back(in);
  for (int h : hidden) {
    if (h < 1)
      throw std::invalid_argument("hidden layer size must be >= 1, got " + std::to_string(h));
    sizes.push_back(h);
  }
  sizes.push_back(out);
  if (!glorot) return nn::MakeMlp<float>(sizes, nn::Activation::kRelu, output, rng);
  // MakeMlp's layers with every Dense Glorot-uniform (MATLAB's fullyConnectedLayer default).
  Net net;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    net.Emplace<nn::Dense<float>>(sizes[i], sizes[i + 1], rng, nn::DenseInit::kGlorotUniform);
    const nn::Activation act = i + 2 == sizes.size() ? output : nn::Activation::kRelu;
    if (act != nn::Activation::kNone) net.Emplace<nn::ActivationLayer<float>>(act, sizes[i + 1]);
  }
  return net;
}

void PrepareGradients(std::span<nn::Parameter<float>* const> params,
                      const ActorCriticConfig& config) {
  nn::AddL2Gradient<float>(params, config.l2_regularization, config.l2_biases);
  if (config.gradient_threshold_per_parameter) {
    nn::ClipGradNormPerParameter<float>(params, config.gradient_threshold);
  } else {
    nn::ClipGradNorm<float>(params, config.gradient_threshold);
  }
}

double FitCritic(Net& critic, Net::Workspace& ws, nn::Adam<float>& adam,
                 const nn::Matrix<float>& input, const nn::Matrix<float>& y,
                 const ActorCriticConfig& config, nn::Matrix<float>& grad) {
  critic.ZeroGrad();
  const nn::Matrix<float>& prediction = critic.Forward(input, ws);
  const double loss = nn::MseLoss<float>(prediction, y, &grad);
  critic.Backward(grad, ws);
  PrepareGradients(critic.parameters(), config);
  adam.Step();
  return loss;
}

}  // namespace internal

namespace {

void ActorForward(const nn::Sequential<float>& actor, nn::Sequential<float>::Workspace& ws,
                  nn::Matrix<float>& input, ActorKind kind, int action_dim,
                  const Eigen::Ref<const Eigen::VectorXd>& observation,
                  Eigen::Ref<Eigen::VectorXd> action) {
  if (observation.size() != actor.input_size()) {
    throw std::invalid_argument("policy: expected an observation of size " +
                                std::to_string(actor.input_size()) + ", got " +
                                std::to_string(observation.size()));
  }
  if (action.size() != action_dim) {
    throw std::invalid_argument("policy: expected an action buffer of size " +
                                std::to_string(action_dim) + ", got " +
                                std::to_string(action.size()));
  }
  input.resize(observation.size(), 1);
  input.col(0) = observation.cast<float>();
  const nn::Matrix<float>& out = actor.Forward(input, ws);
  for (int i = 0; i < action_dim; ++i) {
    const float a = kind == ActorKind::kTanhGaussian ? std::tanh(out(i, 0)) : out(i, 0);
    action[i] = std::clamp(static_cast<double>(a), -1.0, 1.0);
  }
}

constexpr std::string_view kPolicyKind = "rlnav-policy";

}  // namespace

ActorPolicy::ActorPolicy(nn::Sequential<float> actor, ActorKind kind, int action_dim)
    : actor_(std::move(actor)), kind_(kind), action_dim_(action_dim) {}

void ActorPolicy::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  ActorForward(actor_, workspace_, input_, kind_, action_dim_, input.observation, action);
}

Agent::Agent(int observation_dim, int action_dim, ActorKind kind, nn::Sequential<float> actor)
    : observation_dim_(observation_dim),
      action_dim_(action_dim),
      kind_(kind),
      actor_(std::move(actor)) {}

void Agent::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  ActorForward(actor_, act_workspace_, act_input_, kind_, action_dim_, input.observation, action);
}

std::string Agent::PolicyBytes() const {
  ArchiveWriter out;
  out.PutString("kind", kPolicyKind);
  out.PutString("algorithm", algorithm());
  out.PutInt("observation_dim", observation_dim_);
  out.PutInt("action_dim", action_dim_);
  std::vector<double> hidden;
  // Dense layers alternate with activations: every Dense but the last is a hidden layer.
  for (nn::Index i = 0; i < actor_.size(); ++i) {
    if (actor_.layer(i).kind() == "dense") {
      hidden.push_back(static_cast<double>(actor_.layer(i).output_size()));
    }
  }
  hidden.pop_back();
  out.PutDoubles("hidden", hidden);
  nn::PutParameters(out, "actor", actor_.parameters());
  return out.Bytes();
}

void Agent::SavePolicy(const std::filesystem::path& path) const {
  WriteFileAtomically(path, PolicyBytes());
}

std::unique_ptr<ActorPolicy> LoadPolicy(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadTextFile(path);
  } catch (const InputError& e) {
    throw CheckpointError(e.what());
  }
  return ParsePolicy(bytes, path.string());
}

std::unique_ptr<ActorPolicy> ParsePolicy(std::string_view bytes, const std::string& name) {
  const ArchiveReader in = ArchiveReader::Parse(bytes, name);
  if (!in.Has("kind") || in.GetString("kind") != kPolicyKind) {
    throw CheckpointError(name + ": not an rlnav policy file (kind is not " +
                          std::string(kPolicyKind) + ")");
  }
  const std::string& algorithm = in.GetString("algorithm");
  const ActorKind kind = algorithm == "sac" ? ActorKind::kTanhGaussian : ActorKind::kDeterministic;
  if (algorithm != "sac" && algorithm != "td3" && algorithm != "ddpg") {
    throw CheckpointError(name + ": unknown algorithm " + QuoteExcerpt(algorithm));
  }
  // The sizes are checked before the network is allocated: each within bounds, and together
  // asking for no more parameters than the file can hold (4 bytes each), so a corrupted size is a
  // CheckpointError naming the key instead of an exception from the layers or a huge allocation.
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw CheckpointError(name + ": " + key + ": " + what);
  };
  constexpr std::int64_t kMaxSize = 1 << 20;
  const auto size = [&](const std::string& key, double value) {
    if (!(value >= 1.0 && value <= static_cast<double>(kMaxSize) && value == std::floor(value))) {
      std::ostringstream got;
      got << value;
      fail(key, "expected an integer from 1 to " + std::to_string(kMaxSize) + ", got " + got.str());
    }
    return static_cast<int>(value);
  };
  const auto integer = [&](const std::string& key) {
    const std::int64_t v = in.GetInt(key);
    if (v < 1 || v > kMaxSize) {
      fail(key, "expected an integer from 1 to " + std::to_string(kMaxSize) + ", got " +
                    std::to_string(v));
    }
    return static_cast<int>(v);
  };
  const int obs = integer("observation_dim");
  const int act = integer("action_dim");
  std::vector<double> hidden_d(in.DoubleCount("hidden"));
  in.GetDoubles("hidden", hidden_d);
  std::vector<int> hidden;
  for (std::size_t i = 0; i < hidden_d.size(); ++i)
    hidden.push_back(size("hidden[" + std::to_string(i) + "]", hidden_d[i]));
  double parameters = 0.0;
  int fan_in = obs;
  for (const int h : hidden) {
    parameters += (static_cast<double>(fan_in) + 1.0) * h;
    fan_in = h;
  }
  parameters +=
      (static_cast<double>(fan_in) + 1.0) * (kind == ActorKind::kTanhGaussian ? 2 : 1) * act;
  if (const auto size_bytes = static_cast<double>(bytes.size()); 4.0 * parameters > size_bytes) {
    std::ostringstream what;
    what << "expected sizes whose " << parameters << " parameters fit in the file's " << size_bytes
         << " bytes";
    fail("observation_dim, hidden, action_dim", what.str());
  }
  std::mt19937_64 rng(0);  // values are overwritten by the file
  nn::Sequential<float> actor = internal::MakeNetwork(
      obs, hidden, kind == ActorKind::kTanhGaussian ? 2 * act : act,
      kind == ActorKind::kTanhGaussian ? nn::Activation::kNone : nn::Activation::kTanh,
      /*glorot=*/false, rng);
  nn::GetParameters(in, "actor", actor.parameters());
  return std::make_unique<ActorPolicy>(std::move(actor), kind, act);
}

}  // namespace rlnav::agents
