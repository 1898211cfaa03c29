#include "rlnav/agents/replay_buffer.h"

#include <stdexcept>
#include <string>

namespace rlnav::agents {

ReplayBuffer::ReplayBuffer(int observation_dim, int action_dim, std::int64_t capacity)
    : observation_dim_(observation_dim), action_dim_(action_dim), capacity_(capacity) {
  if (observation_dim < 1 || action_dim < 1 || capacity < 1) {
    throw std::invalid_argument("ReplayBuffer: dimensions and capacity must be >= 1, got obs " +
                                std::to_string(observation_dim) + ", action " +
                                std::to_string(action_dim) + ", capacity " +
                                std::to_string(capacity));
  }
  observations_.resize(observation_dim, capacity);
  actions_.resize(action_dim, capacity);
  rewards_.resize(1, capacity);
  next_observations_.resize(observation_dim, capacity);
  terminals_.resize(1, capacity);
  steps_.resize(1, capacity);
}

void ReplayBuffer::Add(const Eigen::Ref<const Eigen::VectorXd>& observation,
                       const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
                       const Eigen::Ref<const Eigen::VectorXd>& next_observation, bool terminal,
                       int steps) {
  if (observation.size() != observation_dim_ || next_observation.size() != observation_dim_ ||
      action.size() != action_dim_) {
    throw std::invalid_argument(
        "ReplayBuffer::Add: expected observation size " + std::to_string(observation_dim_) +
        " and action size " + std::to_string(action_dim_) + ", got " +
        std::to_string(observation.size()) + "/" + std::to_string(next_observation.size()) +
        " and " + std::to_string(action.size()));
  }
  if (steps < 1) {
    throw std::invalid_argument("ReplayBuffer::Add: steps: expected >= 1, got " +
                                std::to_string(steps));
  }
  observations_.col(next_) = observation.cast<float>();
  actions_.col(next_) = action.cast<float>();
  rewards_(0, next_) = static_cast<float>(reward);
  next_observations_.col(next_) = next_observation.cast<float>();
  terminals_(0, next_) = terminal ? 1.0f : 0.0f;
  steps_(0, next_) = static_cast<float>(steps);
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::Sample(int batch_size, std::mt19937_64& rng, Batch* out) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::Sample: the buffer is empty");
  if (batch_size < 1) {
    throw std::invalid_argument("ReplayBuffer::Sample: batch_size must be >= 1, got " +
                                std::to_string(batch_size));
  }
  out->observations.resize(observation_dim_, batch_size);
  out->actions.resize(action_dim_, batch_size);
  out->rewards.resize(1, batch_size);
  out->next_observations.resize(observation_dim_, batch_size);
  out->terminals.resize(1, batch_size);
  out->steps.resize(1, batch_size);
  std::uniform_int_distribution<std::int64_t> pick(0, size_ - 1);
  for (int b = 0; b < batch_size; ++b) {
    const std::int64_t i = pick(rng);
    out->observations.col(b) = observations_.col(i);
    out->actions.col(b) = actions_.col(i);
    out->rewards(0, b) = rewards_(0, i);
    out->next_observations.col(b) = next_observations_.col(i);
    out->terminals(0, b) = terminals_(0, i);
    out->steps(0, b) = steps_(0, i);
  }
}

void ReplayBuffer::Get(std::int64_t i, Batch* out) const {
  if (i < 0 || i >= size_) {
    throw std::out_of_range("ReplayBuffer::Get: index " + std::to_string(i) + " outside [0, " +
                            std::to_string(size_) + ")");
  }
  const std::int64_t slot = size_ < capacity_ ? i : (next_ + i) % capacity_;
  out->observations = observations_.col(slot);
  out->actions = actions_.col(slot);
  out->rewards = rewards_.col(slot);
  out->next_observations = next_observations_.col(slot);
  out->terminals = terminals_.col(slot);
  out->steps = steps_.col(slot);
}

void ReplayBuffer::Save(std::string_view prefix, ArchiveWriter& out) const {
  out.PutInt(ArchiveKey(prefix, "observation_dim"), observation_dim_);
  out.PutInt(ArchiveKey(prefix, "action_dim"), action_dim_);
  out.PutInt(ArchiveKey(prefix, "size"), size_);
  out.PutInt(ArchiveKey(prefix, "next"), next_);
  // Only the filled slots; columns are contiguous in column-major storage.
  auto put = [&](std::string_view name, const nn::Matrix<float>& m) {
    out.PutFloats(ArchiveKey(prefix, name), {m.data(), static_cast<std::size_t>(m.rows() * size_)});
  };
  put("observations", observations_);
  put("actions", actions_);
  put("rewards", rewards_);
  put("next_observations", next_observations_);
  put("terminals", terminals_);
  put("steps", steps_);
}

void ReplayBuffer::Load(std::string_view prefix, const ArchiveReader& in) {
  if (in.GetInt(ArchiveKey(prefix, "observation_dim")) != observation_dim_ ||
      in.GetInt(ArchiveKey(prefix, "action_dim")) != action_dim_) {
    throw ArchiveError(in.name() + ": replay buffer dimensions differ from the agent's");
  }
  const std::int64_t size = in.GetInt(ArchiveKey(prefix, "size"));
  const std::int64_t next = in.GetInt(ArchiveKey(prefix, "next"));
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_) {
    throw ArchiveError(in.name() + ": replay buffer of " + std::to_string(size) +
                       " transitions does not fit the capacity " + std::to_string(capacity_));
  }
  auto get = [&](std::string_view name, nn::Matrix<float>& m) {
    in.GetFloats(ArchiveKey(prefix, name), {m.data(), static_cast<std::size_t>(m.rows() * size)});
  };
  get("observations", observations_);
  get("actions", actions_);
  get("rewards", rewards_);
  get("next_observations", next_observations_);
  get("terminals", terminals_);
  // Checkpoints written before n-step returns existed hold one-step transitions only.
  if (in.Has(ArchiveKey(prefix, "steps"))) {
    get("steps", steps_);
  } else {
    steps_.leftCols(size).setOnes();
  }
  size_ = size;
  next_ = next;
  if (size_ < capacity_ && next_ != size_) {
    // A full ring of a smaller capacity: its oldest transition is at `next`. Laid out oldest
    // first, the ring continues at size_ as it would have in this capacity; left as it was, the
    // next writes would overwrite [next, size) while size_ grew over empty slots, which sampling
    // would then draw.
    auto rotate = [&](nn::Matrix<float>& m) {
      const nn::Matrix<float> filled = m.leftCols(size_);
      m.leftCols(size_ - next_) = filled.rightCols(size_ - next_);
      m.middleCols(size_ - next_, next_) = filled.leftCols(next_);
    };
    for (nn::Matrix<float>* m :
         {&observations_, &actions_, &rewards_, &next_observations_, &terminals_, &steps_})
      rotate(*m);
    next_ = size_;
  }
}

}  // namespace rlnav::agents
