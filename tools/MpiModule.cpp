// The module cairn-mpi.so (tools/MpiBackend.h): the only code that calls Open MPI, loaded by
// tools/Mpi.cpp when the command line holds --mpi.
#include <climits>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

#include "tools/MpiBackend.h"

// The C interface only: Open MPI's deprecated C++ bindings are not used.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

namespace cairn::tools::mpi {
namespace {

int toCount(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("an MPI message of more than 2 GB (" + std::to_string(n) +
                            " bytes); run on more ranks");
  return static_cast<int>(n);
}

class MpiCommunicator final : public verifier::Communicator {
 public:
  MpiCommunicator() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // Point-to-point messages on a communicator of their own, so that no tag of theirs can
    // match a message of anything else on MPI_COMM_WORLD.
    MPI_Comm_dup(MPI_COMM_WORLD, &messages_);
  }
  ~MpiCommunicator() override { MPI_Comm_free(&messages_); }
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(std::span<std::uint64_t> v) override {
    MPI_Allreduce(MPI_IN_PLACE, v.data(), toCount(v.size()), MPI_UINT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
  }
  void max(std::span<std::uint64_t> v) override {
    MPI_Allreduce(MPI_IN_PLACE, v.data(), toCount(v.size()), MPI_UINT64_T, MPI_MAX,
                  MPI_COMM_WORLD);
  }
  void allToAll(const std::vector<std::vector<std::uint8_t>>& send,
                std::vector<std::uint8_t>& recv, std::vector<std::size_t>& from) override {
    const auto n = static_cast<std::size_t>(size_);
    std::vector<int> sendCounts(n), sendAt(n), recvCounts(n), recvAt(n);
    std::vector<std::uint8_t> flat;
    for (std::size_t r = 0; r < n; ++r) {
      sendAt[r] = toCount(flat.size());
      sendCounts[r] = toCount(send[r].size());
      flat.insert(flat.end(), send[r].begin(), send[r].end());
      if (static_cast<int>(r) != rank_) bytesSent_ += send[r].size();
    }
    toCount(flat.size());
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    from.assign(n + 1, 0);
    for (std::size_t r = 0; r < n; ++r) from[r + 1] = from[r] + static_cast<std::size_t>(recvCounts[r]);
    for (std::size_t r = 0; r < n; ++r) recvAt[r] = toCount(from[r]);
    recv.resize(from[n]);
    MPI_Alltoallv(flat.data(), sendCounts.data(), sendAt.data(), MPI_BYTE, recv.data(),
                  recvCounts.data(), recvAt.data(), MPI_BYTE, MPI_COMM_WORLD);
  }
  std::vector<std::vector<std::uint8_t>> allGather(std::span<const std::uint8_t> mine) override {
    return collect(mine, true);
  }
  std::vector<std::vector<std::uint8_t>> gather(std::span<const std::uint8_t> mine) override {
    return collect(mine, false);
  }
  void send(int to, std::span<const std::uint8_t> bytes) override {
    MPI_Send(bytes.data(), toCount(bytes.size()), MPI_BYTE, to, 0, messages_);
    if (to != rank_) bytesSent_ += bytes.size();
  }
  bool poll(int& from, std::vector<std::uint8_t>& bytes) override {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, 0, messages_, &arrived, &status);
    if (!arrived) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    bytes.resize(static_cast<std::size_t>(count));
    from = status.MPI_SOURCE;
    MPI_Recv(bytes.data(), count, MPI_BYTE, from, 0, messages_, MPI_STATUS_IGNORE);
    return true;
  }

 private:
  std::vector<std::vector<std::uint8_t>> collect(std::span<const std::uint8_t> mine, bool all) {
    const auto n = static_cast<std::size_t>(size_);
    int count = toCount(mine.size());
    std::vector<int> counts(n), at(n);
    if (all)
      MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    else
      MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::size_t total = 0;
    for (std::size_t r = 0; r < n; ++r) {
      at[r] = toCount(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    std::vector<std::uint8_t> flat(all || rank_ == 0 ? total : 0);
    if (all || rank_ != 0) bytesSent_ += mine.size() * (all ? n - 1 : 1);
    if (all)
      MPI_Allgatherv(mine.data(), count, MPI_BYTE, flat.data(), counts.data(), at.data(),
                     MPI_BYTE, MPI_COMM_WORLD);
    else
      MPI_Gatherv(mine.data(), count, MPI_BYTE, flat.data(), counts.data(), at.data(), MPI_BYTE,
                  0, MPI_COMM_WORLD);
    std::vector<std::vector<std::uint8_t>> out;
    if (!all && rank_ != 0) return out;
    for (std::size_t r = 0; r < n; ++r)
      out.emplace_back(flat.begin() + at[r], flat.begin() + at[r] + counts[r]);
    return out;
  }
  int rank_ = 0, size_ = 1;
  MPI_Comm messages_ = MPI_COMM_NULL;
};

std::unique_ptr<MpiCommunicator>& worldPtr() {
  static std::unique_ptr<MpiCommunicator> w;
  return w;
}

verifier::Communicator* start(int* argc, char*** argv) {
  // Funneled: `sweep --mpi` verifies on threads while the main thread alone talks MPI.
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  worldPtr() = std::make_unique<MpiCommunicator>();
  return worldPtr().get();
}

void finish() {
  worldPtr().reset();
  MPI_Finalize();
}

int ranksOnThisMachine() {
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  int n = 1;
  MPI_Comm_size(local, &n);
  MPI_Comm_free(&local);
  return n;
}

void abortAll(int code) { MPI_Abort(MPI_COMM_WORLD, code); }

}  // namespace
}  // namespace cairn::tools::mpi

extern "C" __attribute__((visibility("default"))) const cairn::tools::mpi::MpiBackend*
cairn_mpi_backend() {
  using namespace cairn::tools::mpi;
  static constexpr MpiBackend kTable{kMpiBackendAbi, &start, &finish, &ranksOnThisMachine,
                                     &abortAll};
  return &kTable;
}
