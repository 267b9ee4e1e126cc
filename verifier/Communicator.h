#pragma once
// The collective operations a search spread over several processes needs (Open MPI in the CLI,
// tools/MpiCommunicator.cpp), behind an interface so that the verifier does not depend on MPI
// and the same driver runs as one process (LocalCommunicator) when there is no mpirun.
//
// Every call is collective: every rank makes the same calls in the same order, or the run hangs.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <utility>
#include <vector>

namespace cairn::verifier {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Element-wise sum (max) of `v` over the ranks, in place; every rank gets the result.
  virtual void sum(std::span<std::uint64_t> v) = 0;
  virtual void max(std::span<std::uint64_t> v) = 0;
  // send[r] goes to rank r; on return recv holds what every rank sent here, rank by rank, and
  // from[r] is where rank r's bytes start (from[size()] == recv.size()).
  virtual void allToAll(const std::vector<std::vector<std::uint8_t>>& send,
                        std::vector<std::uint8_t>& recv, std::vector<std::size_t>& from) = 0;
  // Every rank's `mine`, by rank, on every rank.
  virtual std::vector<std::vector<std::uint8_t>> allGather(std::span<const std::uint8_t> mine) = 0;
  // Every rank's `mine`, by rank, on rank 0 (empty elsewhere).
  virtual std::vector<std::vector<std::uint8_t>> gather(std::span<const std::uint8_t> mine) = 0;
  // Point to point, not collective: for work one rank hands out as others ask for it
  // (verifier/SweepDistribution.h). send() delivers `bytes` to rank `to`; messages from one rank
  // to another arrive in the order sent. It may wait until `to` polls, so a protocol over it
  // must never have two ranks sending to each other at once (request and reply do not).
  virtual void send(int to, std::span<const std::uint8_t> bytes) = 0;
  // A message sent here by any rank, if one has arrived: true with `from` and `bytes` set;
  // false at once otherwise (the caller sleeps between polls rather than spin a core).
  virtual bool poll(int& from, std::vector<std::uint8_t>& bytes) = 0;
  // Bytes this rank sent to other ranks so far (what it sent itself is not counted).
  std::uint64_t bytesSent() const { return bytesSent_; }

 protected:
  std::uint64_t bytesSent_ = 0;
};

// One process: every collective is the identity.
class LocalCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<std::uint64_t>) override {}
  void max(std::span<std::uint64_t>) override {}
  void allToAll(const std::vector<std::vector<std::uint8_t>>& send,
                std::vector<std::uint8_t>& recv, std::vector<std::size_t>& from) override {
    recv = send.at(0);
    from = {0, recv.size()};
  }
  std::vector<std::vector<std::uint8_t>> allGather(std::span<const std::uint8_t> mine) override {
    return {std::vector<std::uint8_t>(mine.begin(), mine.end())};
  }
  std::vector<std::vector<std::uint8_t>> gather(std::span<const std::uint8_t> mine) override {
    return allGather(mine);
  }
  // The only rank is this one: a message to itself waits here until polled.
  void send(int, std::span<const std::uint8_t> bytes) override {
    mailbox_.emplace_back(bytes.begin(), bytes.end());
  }
  bool poll(int& from, std::vector<std::uint8_t>& bytes) override {
    if (mailbox_.empty()) return false;
    from = 0;
    bytes = std::move(mailbox_.front());
    mailbox_.pop_front();
    return true;
  }

 private:
  std::deque<std::vector<std::uint8_t>> mailbox_;
};

}  // namespace cairn::verifier
