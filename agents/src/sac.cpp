#include "rlnav/agents/sac.h"

#include <algorithm>
#include <stdexcept>

#include "internal.h"
#include "pair_runner.h"

namespace rlnav::agents {

void SampleTanhGaussianAction(const Eigen::Ref<const Eigen::VectorXf>& out, double log_std_min,
                              double log_std_max, std::mt19937_64& rng,
                              Eigen::Ref<Eigen::VectorXd> action) {
  const Eigen::Index a_dim = action.size();
  if (out.size() != 2 * a_dim) {
    throw std::invalid_argument("SampleTanhGaussianAction: expected " + std::to_string(2 * a_dim) +
                                " actor outputs for " + std::to_string(a_dim) + " actions, got " +
                                std::to_string(out.size()));
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index i = 0; i < a_dim; ++i) {
    const double ls = std::clamp(static_cast<double>(out(a_dim + i)), log_std_min, log_std_max);
    action[i] = std::tanh(static_cast<double>(out(i)) + std::exp(ls) * normal(rng));
  }
}

namespace {

// The config, checked before any network is built from it (hidden sizes up to kMaxHiddenSize).
const SacConfig& Checked(const SacConfig& config) {
  ValidateConfig(config, "agent.sac.");
  return config;
}

}  // namespace

SacAgent::SacAgent(int observation_dim, int action_dim, const SacConfig& config,
                   std::mt19937_64& rng)
    : Agent(observation_dim, action_dim, ActorKind::kTanhGaussian,
            internal::MakeNetwork(observation_dim, Checked(config).hidden, 2 * action_dim,
                                  nn::Activation::kNone, config.glorot_init, rng)),
      config_(config) {
  for (int i = 0; i < 2; ++i) {
    critics_.push_back(internal::MakeNetwork(observation_dim + action_dim, config.hidden, 1,
                                             nn::Activation::kNone, config.glorot_init, rng));
  }
  target_critics_ = critics_;
  actor_adam_ = std::make_unique<nn::Adam<float>>(
      actor_.parameters(), nn::AdamConfig{.learning_rate = config.actor_learning_rate});
  for (auto& critic : critics_) {
    critic_adams_.push_back(std::make_unique<nn::Adam<float>>(
        critic.parameters(), nn::AdamConfig{.learning_rate = config.critic_learning_rate}));
  }
  log_alpha_.push_back(
      {"log_alpha",
       nn::Matrix<float>::Constant(1, 1, std::log(static_cast<float>(config.initial_alpha))),
       nn::Matrix<float>::Zero(1, 1)});
  log_alpha_ptr_.push_back(&log_alpha_[0]);
  alpha_adam_ = std::make_unique<nn::Adam<float>>(
      log_alpha_ptr_, nn::AdamConfig{.learning_rate = config.alpha_learning_rate});
  critic_ws_.resize(2);
  target_ws_.resize(2);
  pair_ = std::make_unique<internal::PairRunner>();
}

SacAgent::~SacAgent() = default;

void SacAgent::SetUpdateThreads(int threads) {
  if (threads != 1 && threads != 2) {
    throw std::invalid_argument("SacAgent: update threads: expected 1 or 2, got " +
                                std::to_string(threads));
  }
  pair_->SetThreaded(threads == 2);
}

void SacAgent::Sample(const nn::Matrix<float>& out, const nn::Matrix<float>& noise) {
  const int a_dim = action_dim_;
  const nn::Index b = out.cols();
  action_.resize(a_dim, b);
  pre_tanh_.resize(a_dim, b);
  log_std_.resize(a_dim, b);
  log_prob_.setZero(1, b);
  const float lo = static_cast<float>(config_.log_std_min);
  const float hi = static_cast<float>(config_.log_std_max);
  for (nn::Index j = 0; j < b; ++j) {
    for (int i = 0; i < a_dim; ++i) {
      const float mean = out(i, j);
      const float ls = std::clamp(out(a_dim + i, j), lo, hi);
      const float u = mean + std::exp(ls) * noise(i, j);
      log_std_(i, j) = ls;
      pre_tanh_(i, j) = u;
      action_(i, j) = std::tanh(u);
      log_prob_(0, j) += TanhGaussianLogProb(u, mean, ls);
    }
  }
}

void SacAgent::Explore(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
                       Eigen::Ref<Eigen::VectorXd> action) {
  if (observation.size() != observation_dim_ || action.size() != action_dim_) {
    throw std::invalid_argument("SacAgent::Explore: expected observation size " +
                                std::to_string(observation_dim_) + " and action size " +
                                std::to_string(action_dim_));
  }
  act_input_.resize(observation_dim_, 1);
  act_input_.col(0) = observation.cast<float>();
  const nn::Matrix<float>& out = actor_.Forward(act_input_, act_workspace_);
  SampleTanhGaussianAction(out.col(0), config_.log_std_min, config_.log_std_max, rng, action);
}

void SacAgent::ComputeTargets(const Batch& batch, const nn::Matrix<float>& noise,
                              nn::Matrix<float>* y) {
  Sample(actor_.Forward(batch.next_observations, actor_ws_), noise);
  internal::Concat(batch.next_observations, action_, input_);
  const nn::Matrix<float>* q_target[2] = {nullptr, nullptr};
  pair_->Run([&](int i) {
    const auto u = static_cast<std::size_t>(i);
    q_target[i] = &target_critics_[u].Forward(input_, target_ws_[u]);
  });
  q_min_ = q_target[0]->cwiseMin(*q_target[1]);
  const float alpha = static_cast<float>(this->alpha());
  const float gamma = static_cast<float>(config_.gamma);
  if (internal::IsMultiStep(batch)) {  // n-step returns: the bootstrap is discounted by gamma^m
    *y = (batch.rewards.array() + internal::Discounts(batch, gamma).array() *
                                      (1.0f - batch.terminals.array()) *
                                      (q_min_.array() - alpha * log_prob_.array()))
             .matrix();
    return;
  }
  *y = (batch.rewards.array() +
        gamma * (1.0f - batch.terminals.array()) * (q_min_.array() - alpha * log_prob_.array()))
           .matrix();
}

UpdateStats SacAgent::Update(const Batch& batch, std::mt19937_64& rng) {
  const int b = batch.size();
  const int a_dim = action_dim_;
  const float inv_b = 1.0f / static_cast<float>(b);
  UpdateStats stats;
  noise_.resize(a_dim, b);
  internal::FillNormal(rng, noise_);
  ComputeTargets(batch, noise_, &y_);

  internal::Concat(batch.observations, batch.actions, input_);
  double losses[2] = {0.0, 0.0};
  pair_->Run([&](int i) {
    const auto u = static_cast<std::size_t>(i);
    losses[i] = internal::FitCritic(critics_[u], critic_ws_[u], *critic_adams_[u], input_, y_,
                                    config_, critic_grad_[i]);
  });
  double critic_loss = 0.0;
  critic_loss += losses[0];
  critic_loss += losses[1];
  stats.critic_loss = critic_loss / 2.0;

  // Actor: minimise E[alpha log pi(a|s) - min_i Q_i(s, a)] with a reparameterised sample.
  const float alpha = static_cast<float>(this->alpha());
  internal::FillNormal(rng, noise_);
  actor_.ZeroGrad();
  const nn::Matrix<float>& out = actor_.Forward(batch.observations, actor_ws_);
  Sample(out, noise_);
  internal::Concat(batch.observations, action_, input_);
  pair_->Run([&](int i) {
    const auto u = static_cast<std::size_t>(i);
    q_[i] = critics_[u].Forward(input_, critic_ws_[u]);
  });
  q_min_ = q_[0].cwiseMin(q_[1]);
  stats.actor_loss = static_cast<double>((alpha * log_prob_.array() - q_min_.array()).mean());
  // dL/da of the -min Q term: the gradient flows through whichever critic is smaller per sample.
  for (int i = 0; i < 2; ++i) {
    critic_dq_[i].resize(1, b);
    for (int j = 0; j < b; ++j) {
      const bool is_min = i == 0 ? q_[0](0, j) <= q_[1](0, j) : q_[1](0, j) < q_[0](0, j);
      critic_dq_[i](0, j) = is_min ? -inv_b : 0.0f;
    }
  }
  const nn::Matrix<float>* dinput[2] = {nullptr, nullptr};
  pair_->Run([&](int i) {
    const auto u = static_cast<std::size_t>(i);
    dinput[i] = &critics_[u].Backward(critic_dq_[i], critic_ws_[u]);
  });
  grad_.setZero(a_dim, b);
  for (int i = 0; i < 2; ++i)
    grad_ += dinput[i]->bottomRows(a_dim);
  const float lo = static_cast<float>(config_.log_std_min);
  const float hi = static_cast<float>(config_.log_std_max);
  actor_grad_.resize(2 * a_dim, b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < a_dim; ++i) {
      const float a = action_(i, j);
      // d log pi / du = 2 tanh(u); da/du = 1 - tanh(u)^2.
      const float d_u = alpha * inv_b * 2.0f * a + grad_(i, j) * (1.0f - a * a);
      actor_grad_(i, j) = d_u;
      const float raw = out(a_dim + i, j);
      const bool clamped = raw < lo || raw > hi;
      // u = mean + e^{ls} eps: du/dls = e^{ls} eps; log pi has a direct -ls term.
      actor_grad_(a_dim + i, j) =
          clamped ? 0.0f : -alpha * inv_b + d_u * std::exp(log_std_(i, j)) * noise_(i, j);
    }
  }
  const double mean_log_prob = static_cast<double>(log_prob_.mean());
  actor_.Backward(actor_grad_, actor_ws_);
  internal::PrepareGradients(actor_.parameters(), config_);
  actor_adam_->Step();

  // Entropy weight: minimise -log(alpha) (log pi + target entropy), averaged over the batch.
  log_alpha_[0].grad(0, 0) = static_cast<float>(-(mean_log_prob + config_.target_entropy));
  alpha_adam_->Step();

  const float tau = static_cast<float>(config_.tau);
  for (std::size_t i = 0; i < 2; ++i)
    target_critics_[i].SoftUpdateFrom(critics_[i], tau);
  ++updates_;
  stats.alpha = this->alpha();
  return stats;
}

double SacAgent::QValue(const Eigen::Ref<const Eigen::VectorXd>& observation,
                        const Eigen::Ref<const Eigen::VectorXd>& action) {
  value_input_.resize(observation_dim_ + action_dim_, 1);
  value_input_.col(0).head(observation_dim_) = observation.cast<float>();
  value_input_.col(0).tail(action_dim_) = action.cast<float>();
  return static_cast<double>(critics_[0].Forward(value_input_, value_ws_)(0, 0));
}

void SacAgent::Save(ArchiveWriter& out) const {
  out.PutString("agent/algorithm", algorithm());
  nn::PutParameters(out, "agent/actor", actor_.parameters());
  nn::PutAdam(out, "agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    nn::PutParameters(out, internal::Cat({"agent/critic", n}), critics_[i].parameters());
    nn::PutParameters(out, internal::Cat({"agent/target_critic", n}),
                      target_critics_[i].parameters());
    nn::PutAdam(out, internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  nn::PutMatrix(out, "agent/log_alpha", log_alpha_[0].value);
  nn::PutAdam(out, "agent/alpha_adam", *alpha_adam_);
  out.PutInt("agent/updates", updates_);
}

void SacAgent::Load(const ArchiveReader& in) {
  if (in.GetString("agent/algorithm") != algorithm()) {
    throw CheckpointError(in.name() + ": checkpoint holds a '" + in.GetString("agent/algorithm") +
                          "' agent, not 'sac'");
  }
  nn::GetParameters(in, "agent/actor", actor_.parameters());
  nn::GetAdam(in, "agent/actor_adam", *actor_adam_);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    nn::GetParameters(in, internal::Cat({"agent/critic", n}), critics_[i].parameters());
    nn::GetParameters(in, internal::Cat({"agent/target_critic", n}),
                      target_critics_[i].parameters());
    nn::GetAdam(in, internal::Cat({"agent/critic_adam", n}), *critic_adams_[i]);
  }
  nn::GetMatrix(in, "agent/log_alpha", log_alpha_[0].value);
  nn::GetAdam(in, "agent/alpha_adam", *alpha_adam_);
  updates_ = static_cast<long>(in.GetInt("agent/updates"));
}

}  // namespace rlnav::agents
