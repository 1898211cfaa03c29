#include "rlnav/agents/ddpg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "internal.h"
#include "rlnav/io/text.h"

namespace rlnav::agents {

DeterministicAgent::DeterministicAgent(int observation_dim, int action_dim, const Options& options,
                                       std::mt19937_64& rng)
    : Agent(observation_dim, action_dim, ActorKind::kDeterministic,
            internal::MakeNetwork(observation_dim, options.common.hidden, action_dim,
                                  nn::Activation::kTanh, options.common.glorot_init, rng)),
      options_(options),
      twin_(options.twin),
      target_actor_(actor_),
      ou_(options.ou, action_dim),
      matlab_noise_(options.matlab, action_dim) {
  if (options.policy_delay < 1) {
    throw std::invalid_argument("policy_delay must be >= 1, got " +
                                std::to_string(options.policy_delay));
  }
  const int n = twin_ ? 2 : 1;
  for (int i = 0; i < n; ++i) {
    critics_.push_back(internal::MakeNetwork(observation_dim + action_dim, options.common.hidden, 1,
                                             nn::Activation::kNone, options.common.glorot_init,
                                             rng));
  }
  target_critics_ = critics_;
  actor_adam_ = std::make_unique<nn::Adam<float>>(
      actor_.parameters(), nn::AdamConfig{.learning_rate = options.common.actor_learning_rate});
  for (auto& critic : critics_) {
    critic_adams_.push_back(std::make_unique<nn::Adam<float>>(
        critic.parameters(), nn::AdamConfig{.learning_rate = options.common.critic_learning_rate}));
  }
  critic_ws_.resize(static_cast<std::size_t>(n));
  target_ws_.resize(static_cast<std::size_t>(n));
  explore_noise_.resize(action_dim);
}

void DeterministicAgent::Explore(const Eigen::Ref<const Eigen::VectorXd>& observation,
                                 std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> action) {
  Act(PolicyInput{observation, nullptr}, action);
  if (twin_) {
    ou_.Sample(rng, explore_noise_);
  } else if (options_.matlab_noise) {
    matlab_noise_.Sample(rng, explore_noise_);
  } else {
    GaussianNoise{options_.gaussian_std}.Sample(rng, explore_noise_);
  }
  action = (action + explore_noise_).cwiseMax(-1.0).cwiseMin(1.0);
}

void DeterministicAgent::ResetExploration() {
  ou_.Reset();
  matlab_noise_.Reset();
}

void DeterministicAgent::ComputeTargets(const Batch& batch, const nn::Matrix<float>& noise,
                                        nn::Matrix<float>* y) {
  next_action_ = target_actor_.Forward(batch.next_observations, target_actor_ws_);
  if (twin_) {
    // Target policy smoothing (TD3): clipped Gaussian noise on the target action.
    const float sigma = static_cast<float>(options_.target_noise);
    const float clip = static_cast<float>(options_.target_noise_clip);
    next_action_ = (next_action_.array() + (sigma * noise.array()).cwiseMax(-clip).cwiseMin(clip))
                       .cwiseMax(-1.0f)
                       .cwiseMin(1.0f)
                       .matrix();
  }
  internal::Concat(batch.next_observations, next_action_, next_input_);
  y->noalias() = target_critics_[0].Forward(next_input_, target_ws_[0]);
  if (twin_) {
    // Clipped double Q-learning: the smaller of the two target critics.
    *y = y->cwiseMin(target_critics_[1].Forward(next_input_, target_ws_[1]));
  }
  const float gamma = static_cast<float>(options_.common.gamma);
  if (internal::IsMultiStep(batch)) {  // n-step returns: the bootstrap is discounted by gamma^m
    *y = (batch.rewards.array() +
          internal::Discounts(batch, gamma).array() * (1.0f - batch.terminals.array()) * y->array())
             .matrix();
    return;
  }
  *y = (batch.rewards.array() + gamma * (1.0f - batch.terminals.array()) * y->array()).matrix();
}

UpdateStats DeterministicAgent::Update(const Batch& batch, std::mt19937_64& rng) {
  const int b = batch.size();
  UpdateStats stats;
  if (twin_) {
    noise_.resize(action_dim_, b);
    internal::FillNormal(rng, noise_);
  }
  ComputeTargets(batch, noise_, &y_);
  internal::Concat(batch.observations, batch.actions, input_);
  double critic_loss = 0.0;
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    critic_loss += internal::FitCritic(critics_[i], critic_ws_[i], *critic_adams_[i], input_, y_,
                                       options_.common, grad_);
  }
  stats.critic_loss = critic_loss / static_cast<double>(critics_.size());
  ++updates_;
  if (updates_ % options_.policy_delay != 0) return stats;

  // Actor: ascend Q_1(s, mu(s)); dQ/da comes from the critic's input gradient. The critic's own
  // parameter gradients are polluted by this pass and cleared by its next FitCritic.
  actor_.ZeroGrad();
  const nn::Matrix<float>& mu = actor_.Forward(batch.observations, actor_ws_);
  internal::Concat(batch.observations, mu, input_);
  const nn::Matrix<float>& q = critics_[0].Forward(input_, critic_ws_[0]);
  stats.actor_loss = -static_cast<double>(q.mean());
  dq_.setConstant(1, b, -1.0f / static_cast<float>(b));
  const nn::Matrix<float>& dinput = critics_[0].Backward(dq_, critic_ws_[0]);
  grad_ = dinput.bottomRows(action_dim_);
  actor_.Backward(grad_, actor_ws_);
  internal::PrepareGradients(actor_.parameters(), options_.common);
  actor_adam_->Step();

  const float tau = static_cast<float>(options_.common.tau);
  target_actor_.SoftUpdateFrom(actor_, tau);
  for (std::size_t i = 0; i < critics_.size(); ++i)
    target_critics_[i].SoftUpdateFrom(critics_[i], tau);
  return stats;
}

double DeterministicAgent::QValue(const Eigen::Ref<const Eigen::VectorXd>& observation,
                                  const Eigen::Ref<const Eigen::VectorXd>& action) {
  value_input_.resize(observation_dim_ + action_dim_, 1);
  value_input_.col(0).head(observation_dim_) = observation.cast<float>();
  value_input_.col(0).tail(action_dim_) = action.cast<float>();
  return static_cast<double>(critics_[0].Forward(value_input_, value_ws_)(0, 0));
}

void DeterministicAgent::Save(ArchiveWriter& out) const {
  out.PutString("agent/algorithm", algorithm());
  nn::PutParameters(out, "agent/actor", actor_.parameters());
  nn::PutParameters(out, "agent/target_actor", target_actor_.parameters());
  nn::PutAdam(out, "agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    const std::string n = std::to_string(i);
    nn::PutParameters(out, internal::Cat({"agent/critic", n}), critics_[i].parameters());
    nn::PutParameters(out, internal::Cat({"agent/target_critic", n}),
                      target_critics_[i].parameters());
    nn::PutAdam(out, internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  out.PutInt("agent/updates", updates_);
  out.PutDoubles("agent/ou", {ou_.value().data(), static_cast<std::size_t>(ou_.value().size())});
  if (options_.matlab_noise) {  // only then, so that default checkpoints keep their entries
    out.PutDouble("agent/exploration_std", matlab_noise_.std());
    const Eigen::VectorXd& x = matlab_noise_.value();
    out.PutDoubles("agent/exploration_noise", {x.data(), static_cast<std::size_t>(x.size())});
  }
}

void DeterministicAgent::Load(const ArchiveReader& in) {
  if (in.GetString("agent/algorithm") != algorithm()) {
    throw CheckpointError(in.name() + ": checkpoint holds a " +
                          QuoteExcerpt(in.GetString("agent/algorithm")) + " agent, not " +
                          Quote(algorithm()));
  }
  nn::GetParameters(in, "agent/actor", actor_.parameters());
  nn::GetParameters(in, "agent/target_actor", target_actor_.parameters());
  nn::GetAdam(in, "agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    const std::string n = std::to_string(i);
    nn::GetParameters(in, internal::Cat({"agent/critic", n}), critics_[i].parameters());
    nn::GetParameters(in, internal::Cat({"agent/target_critic", n}),
                      target_critics_[i].parameters());
    nn::GetAdam(in, internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  updates_ = static_cast<long>(in.GetInt("agent/updates"));
  Eigen::VectorXd ou(action_dim_);
  in.GetDoubles("agent/ou", {ou.data(), static_cast<std::size_t>(ou.size())});
  ou_.set_value(ou);
  // A checkpoint written without MATLAB's noise (a warm start from a plain DDPG run) has no noise
  // state: the noise then starts fresh, at exploration_std.
  if (options_.matlab_noise && in.Has("agent/exploration_std")) {
    Eigen::VectorXd x(action_dim_);
    in.GetDoubles("agent/exploration_noise", {x.data(), static_cast<std::size_t>(x.size())});
    matlab_noise_.SetState(in.GetDouble("agent/exploration_std"), x);
  }
}

namespace {

DeterministicAgent::Options DdpgOptions(const DdpgConfig& c);
DeterministicAgent::Options Td3Options(const Td3Config& c);

}  // namespace

DdpgAgent::DdpgAgent(int observation_dim, int action_dim, const DdpgConfig& config,
                     std::mt19937_64& rng)
    : DeterministicAgent(observation_dim, action_dim, DdpgOptions(config), rng) {}

Td3Agent::Td3Agent(int observation_dim, int action_dim, const Td3Config& config,
                   std::mt19937_64& rng)
    : DeterministicAgent(observation_dim, action_dim, Td3Options(config), rng) {}

namespace {

DeterministicAgent::Options DdpgOptions(const DdpgConfig& c) {
  ValidateConfig(c, "agent.ddpg.");
  DeterministicAgent::Options o;
  o.twin = false;
  o.common = c;
  o.gaussian_std = c.exploration_std;
  // A constant Gaussian stays on the former path (GaussianNoise), bit for bit.
  o.matlab_noise = c.exploration_ou || c.exploration_std_decay_rate > 0.0;
  o.matlab.ornstein_uhlenbeck = c.exploration_ou;
  o.matlab.std = c.exploration_std;
  o.matlab.std_decay_rate = c.exploration_std_decay_rate;
  o.matlab.std_min = c.exploration_std_min;
  o.matlab.mean_attraction = c.ou_mean_attraction;
  o.matlab.sample_time = c.ou_sample_time;
  return o;
}

DeterministicAgent::Options Td3Options(const Td3Config& c) {
  ValidateConfig(c, "agent.td3.");
  return {.twin = true,
          .common = c,
          .ou = c.exploration,
          .target_noise = c.target_noise,
          .target_noise_clip = c.target_noise_clip,
          .policy_delay = c.policy_delay};
}

}  // namespace

}  // namespace rlnav::agents
