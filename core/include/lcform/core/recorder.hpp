// Records a run in memory, outside the step. Rows go into fixed-size chunks
// that are added as the run goes (one allocation per kRowsPerChunk rows, in
// the observer, never in the step), so a long run holds only what it has
// recorded so far and nothing is reserved for steps that never come. The
// loader has already refused runs whose recording would exceed the output
// cap (scenario_io.hpp, estimate_run_size); should memory still run out, the
// recorder throws std::runtime_error saying so, which the command turns into
// an error message. Writers (CSV) live in experiments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <memory>
#include <vector>

#include "lcform/core/simulator.hpp"

namespace lcform {

struct RobotRow {
  double t = 0.0;
  int robot = 0;
  RobotFrame frame;
};

struct LeaderRow {
  double t = 0.0;
  int team = 0;  // index into Scenario::teams
  LeaderFrame frame;
};

/// A moving obstacle at a recorded step (obstacles.csv).
struct ObstacleRow {
  double t = 0.0;
  int obstacle = -1;  // index into World::obstacles
  MotionState state;  // its reference point, velocity and heading (the truth)
};

struct ConstraintRow {
  double t = 0.0;
  int constraint = 0;  // index into Simulator::constraint_labels()
  ConstraintSample sample;
};

/// An append-only sequence of rows in chunks of kRowsPerChunk: rows never
/// move, growth never copies, and reading is as a const random-access range.
template <class Row>
class ChunkedRows {
 public:
  static constexpr std::size_t kRowsPerChunk = 4096;

  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = Row;
    using difference_type = std::ptrdiff_t;
    using pointer = const Row*;
    using reference = const Row&;
    const_iterator() = default;
    const_iterator(const ChunkedRows* rows, std::size_t i) : rows_(rows), i_(i) {}
    reference operator*() const { return (*rows_)[i_]; }
    pointer operator->() const { return &(*rows_)[i_]; }
    reference operator[](difference_type n) const { return (*rows_)[i_ + static_cast<std::size_t>(n)]; }
    const_iterator& operator++() { ++i_; return *this; }
    const_iterator operator++(int) { const_iterator c = *this; ++i_; return c; }
    const_iterator& operator--() { --i_; return *this; }
    const_iterator operator--(int) { const_iterator c = *this; --i_; return c; }
    const_iterator& operator+=(difference_type n) { i_ += static_cast<std::size_t>(n); return *this; }
    const_iterator& operator-=(difference_type n) { i_ -= static_cast<std::size_t>(n); return *this; }
    friend const_iterator operator+(const_iterator a, difference_type n) { return a += n; }
    friend const_iterator operator+(difference_type n, const_iterator a) { return a += n; }
    friend const_iterator operator-(const_iterator a, difference_type n) { return a -= n; }
    friend difference_type operator-(const const_iterator& a, const const_iterator& b) {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const const_iterator& a, const const_iterator& b) { return a.i_ == b.i_; }
    friend auto operator<=>(const const_iterator& a, const const_iterator& b) { return a.i_ <=> b.i_; }

   private:
    const ChunkedRows* rows_ = nullptr;
    std::size_t i_ = 0;
  };

  void push_back(const Row& row) {
    if (size_ == chunks_.size() * kRowsPerChunk) {
      chunks_.reserve(chunks_.size() + 1);
      chunks_.push_back(std::make_unique<Row[]>(kRowsPerChunk));
    }
    chunks_[size_ / kRowsPerChunk][size_ % kRowsPerChunk] = row;
    ++size_;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Row& operator[](std::size_t i) const { return chunks_[i / kRowsPerChunk][i % kRowsPerChunk]; }
  const Row& front() const { return (*this)[0]; }
  const Row& back() const { return (*this)[size_ - 1]; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size_}; }
  /// Bytes held (whole chunks).
  std::size_t bytes() const { return chunks_.size() * kRowsPerChunk * sizeof(Row); }

 private:
  std::vector<std::unique_ptr<Row[]>> chunks_;
  std::size_t size_ = 0;
};

class Recorder : public StepObserver {
 public:
  explicit Recorder(const Simulator& simulator);
  /// Appends the frame's rows; throws std::runtime_error (naming the time and
  /// what to change) if memory runs out.
  void on_step(const Simulator& simulator, const StepFrame& frame) override;

  const ChunkedRows<RobotRow>& robots() const { return robots_; }
  const ChunkedRows<LeaderRow>& leader() const { return leader_; }
  const ChunkedRows<ConstraintRow>& constraints() const { return constraints_; }
  const ChunkedRows<ObstacleRow>& obstacles() const { return obstacles_; }
  std::int64_t recorded_steps() const { return recorded_steps_; }
  /// Bytes the recording holds now.
  std::size_t bytes() const { return robots_.bytes() + leader_.bytes() + constraints_.bytes() + obstacles_.bytes(); }

 private:
  int every_ = 1;
  ChunkedRows<RobotRow> robots_;
  ChunkedRows<LeaderRow> leader_;  // one row per team and recorded step
  ChunkedRows<ConstraintRow> constraints_;
  ChunkedRows<ObstacleRow> obstacles_;
  std::int64_t recorded_steps_ = 0;
};

}  // namespace lcform
