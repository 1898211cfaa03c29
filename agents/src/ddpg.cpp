#include "rlnav/agents/ddpg.h"

#include <algorithm>
#include <stdexcept>

#include "internal.h"

namespace rlnav::agents {

using internal::Key;

DeterministicAgent::DeterministicAgent(int observation_dim, int action_dim, const Options& options,
                                       std::mt19937_64& rng)
    : Agent(observation_dim, action_dim, ActorKind::kDeterministic,
            internal::MakeNetwork(observation_dim, options.hidden, action_dim,
                                  nn::Activation::kTanh, rng)),
      options_(options),
      twin_(options.twin),
      target_actor_(actor_),
      ou_(options.ou, action_dim) {
  if (options.policy_delay < 1) {
    throw std::invalid_argument("policy_delay must be >= 1, got " +
                                std::to_string(options.policy_delay));
  }
  const int n = twin_ ? 2 : 1;
  for (int i = 0; i < n; ++i) {
    critics_.push_back(internal::MakeNetwork(observation_dim + action_dim, options.hidden, 1,
                                             nn::Activation::kNone, rng));
  }
  target_critics_ = critics_;
  actor_adam_ = std::make_unique<nn::Adam<float>>(
      actor_.parameters(), nn::AdamConfig{.learning_rate = options.actor_lr});
  for (auto& critic : critics_) {
    critic_adams_.push_back(std::make_unique<nn::Adam<float>>(
        critic.parameters(), nn::AdamConfig{.learning_rate = options.critic_lr}));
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
  } else {
    GaussianNoise{options_.gaussian_std}.Sample(rng, explore_noise_);
  }
  action = (action + explore_noise_).cwiseMax(-1.0).cwiseMin(1.0);
}

void DeterministicAgent::ResetExploration() {
  ou_.Reset();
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
  const float gamma = static_cast<float>(options_.gamma);
  if (internal::IsMultiStep(batch)) {  // n-step returns: the bootstrap is discounted by gamma^m
    *y = (batch.rewards.array() + internal::Discounts(batch, gamma).array() *
                                      (1.0f - batch.terminals.array()) * y->array())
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
                                       options_.clip, grad_);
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
  nn::ClipGradNorm<float>(actor_.parameters(), options_.clip);
  actor_adam_->Step();

  const float tau = static_cast<float>(options_.tau);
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
  out.PutParameters("agent/actor", actor_.parameters());
  out.PutParameters("agent/target_actor", target_actor_.parameters());
  out.PutAdam("agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    const std::string n = std::to_string(i);
    out.PutParameters(internal::Cat({"agent/critic", n}), critics_[i].parameters());
    out.PutParameters(internal::Cat({"agent/target_critic", n}), target_critics_[i].parameters());
    out.PutAdam(internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  out.PutInt("agent/updates", updates_);
  out.PutDoubles("agent/ou", {ou_.value().data(), static_cast<std::size_t>(ou_.value().size())});
}

void DeterministicAgent::Load(const ArchiveReader& in) {
  if (in.GetString("agent/algorithm") != algorithm()) {
    throw CheckpointError(in.name() + ": checkpoint holds a '" + in.GetString("agent/algorithm") +
                          "' agent, not '" + std::string(algorithm()) + "'");
  }
  in.GetParameters("agent/actor", actor_.parameters());
  in.GetParameters("agent/target_actor", target_actor_.parameters());
  in.GetAdam("agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < critics_.size(); ++i) {
    const std::string n = std::to_string(i);
    in.GetParameters(internal::Cat({"agent/critic", n}), critics_[i].parameters());
    in.GetParameters(internal::Cat({"agent/target_critic", n}), target_critics_[i].parameters());
    in.GetAdam(internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  updates_ = static_cast<long>(in.GetInt("agent/updates"));
  Eigen::VectorXd ou(action_dim_);
  in.GetDoubles("agent/ou", {ou.data(), static_cast<std::size_t>(ou.size())});
  ou_.set_value(ou);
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
  DeterministicAgent::Options o;
  o.twin = false;
  o.hidden = c.hidden;
  o.actor_lr = c.actor_learning_rate;
  o.critic_lr = c.critic_learning_rate;
  o.clip = c.gradient_threshold;
  o.tau = c.tau;
  o.gamma = c.gamma;
  o.gaussian_std = c.exploration_std;
  o.policy_delay = 1;
  return o;
}

DeterministicAgent::Options Td3Options(const Td3Config& c) {
  DeterministicAgent::Options o;
  o.twin = true;
  o.hidden = c.hidden;
  o.actor_lr = c.actor_learning_rate;
  o.critic_lr = c.critic_learning_rate;
  o.clip = c.gradient_threshold;
  o.tau = c.tau;
  o.gamma = c.gamma;
  o.ou = c.exploration;
  o.target_noise = c.target_noise;
  o.target_noise_clip = c.target_noise_clip;
  o.policy_delay = c.policy_delay;
  return o;
}

}  // namespace

}  // namespace rlnav::agents
