#include "verifier/DistributedSearch.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>

#include "verifier/CounterexampleOf.h"
#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/KeyCoding.h"
#include "verifier/MemoryBudget.h"
#include "verifier/StructureModel.h"
#include "verifier/WireBytes.h"
#include "verifier/search/KeyWidth.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/WalkBack.h"

namespace cairn::verifier {
namespace {

constexpr std::string_view kMagic = "cairn-checkpoint\n";
constexpr std::uint64_t kFormat = 1;

// The fields of a checkpoint and of the messages between ranks; a short one is a damaged
// checkpoint.
class Reader : public WireReader<CheckpointMismatch> {
 public:
  Reader(const std::uint8_t* p, std::size_t n)
      : WireReader({p, n}, "the checkpoint is truncated or damaged") {}
};

// The first "key=value" line in which two fingerprints differ, worded for the user.
std::optional<std::string> fingerprintDifference(const std::string& stored,
                                                 const std::string& wanted) {
  if (stored == wanted) return std::nullopt;
  auto lines = [](const std::string& s) {
    std::vector<std::pair<std::string, std::string>> out;
    std::size_t at = 0;
    while (at < s.size()) {
      std::size_t end = s.find('\n', at);
      if (end == std::string::npos) end = s.size();
      const std::string line = s.substr(at, end - at);
      const std::size_t eq = line.find('=');
      out.emplace_back(line.substr(0, eq), eq == std::string::npos ? "" : line.substr(eq + 1));
      at = end + 1;
    }
    return out;
  };
  const auto a = lines(stored), b = lines(wanted);
  // Not a structured binding: clang 14 cannot capture one in the lambda.
  for (const auto& entry : b) {
    const std::string& key = entry.first;
    const std::string& value = entry.second;
    auto it = std::find_if(a.begin(), a.end(), [&](const auto& kv) { return kv.first == key; });
    const std::string old = it == a.end() ? "(none)" : it->second;
    if (old != value)
      return "the checkpoint was written for " + key + " " + old + ", this run has " + key + " " +
             value;
  }
  return std::string("the checkpoint was written for another run");
}

template <std::size_t K>
class Driver {
 public:
  using Model = StructureModel<K>;
  using Key = typename Model::Key;

  Driver(const Model& model, const SearchOptions& options, const DistributedOptions& d,
         Communicator& comm)
      : model_(model),
        options_(options),
        d_(d),
        comm_(comm),
        rank_(comm.rank()),
        size_(comm.size()),
        w_(model.structureWords()) {}

  SearchStats run(DistributedStats& cost);
  const std::vector<Key>& path() const { return path_; }

 private:
  // A stored layer: its keys delta-encoded in blocks of about kBlockKeys, never splitting the
  // keys of one projection, so that the candidates of one projection are in one block.
  static constexpr std::size_t kBlockKeys = 1024;
  struct Block {
    Key first;
    std::uint64_t count = 0, offset = 0, bytes = 0;
  };
  struct Stored {
    std::vector<std::uint8_t> bytes;
    std::vector<Block> blocks;
  };

  static bool keyLess(const Key& a, const Key& b) { return key_coding::keyLess<K>(a, b); }
  bool structureLess(const Key& a, const Key& b) const {
    return key_coding::structureLess<K>(a, b, w_);
  }
  bool sameStructure(const Key& a, const Key& b) const {
    return key_coding::sameStructure<K>(a, b, w_);
  }
  // The rank that owns every key with this projection.
  int owner(const Key& k) const { return ownerAmong(k, static_cast<std::uint64_t>(size_)); }
  int ownerAmong(const Key& k, std::uint64_t ranks) const {
    if (ranks == 1) return 0;
    std::uint64_t h = 0;
    for (std::size_t i = 0; i < w_; ++i) {
      h ^= k[i];
      h ^= h >> 33;
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 33;
    }
    return static_cast<int>((static_cast<unsigned __int128>(h) * ranks) >> 64);
  }
  void sortUnique(std::vector<Key>& v) {
    key_coding::sortKeys<K>(v, sortBuffer_);
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  static Word hashOf(const Key& k) { return key_coding::hashOf<K>(k); }
  double elapsed() const { return guard_.elapsed(); }
  // The clock's two reasons apart, so that the ranks can agree on each.
  bool interrupted() const { return guard_.clock() == Limit::Interrupted; }
  bool timeUp() const { return guard_.clock() == Limit::Time; }
  bool memoryUp() const { return guard_.memoryNear(); }

  // Appends the count, the byte length and the delta encoding of sorted keys.
  static void encodeRun(std::span<const Key> keys, std::vector<std::uint8_t>& out) {
    putU64(out, keys.size());
    const std::size_t lengthAt = out.size();
    putU64(out, 0);
    const std::size_t at = out.size();
    out.resize(at + key_coding::maxEncodedBytes<K>(keys.size()));
    std::uint8_t* end = key_coding::encode<K>(keys, out.data() + at);
    out.resize(static_cast<std::size_t>(end - out.data()));
    setU64(out, lengthAt, out.size() - at);
  }
  // Reads what encodeRun() wrote, appending the keys: the messages between the ranks of one run
  // (a checkpoint is read by readRun() below).
  static void decodeRun(Reader& in, std::vector<Key>& out) {
    const std::uint64_t n = in.u64();
    const std::span<const std::uint8_t> bytes = in.bytes(in.u64());
    if (n > bytes.size()) throw CheckpointMismatch("the checkpoint is damaged (a layer's size)");
    const std::size_t at = out.size();
    out.resize(at + n);
    const std::uint8_t* p = bytes.data();
    key_coding::decode<K>(p, n, out.data() + at);
    if (p != bytes.data() + bytes.size())
      throw CheckpointMismatch("the checkpoint is damaged (a layer's encoding)");
  }

  // decodeRun() for a checkpoint's bytes, which may be anything: the count is checked against
  // the bytes before anything is allocated, and the encoding is read within its bounds.
  static void readRun(Reader& in, std::vector<Key>& out) {
    const std::uint64_t n = in.u64();
    const std::span<const std::uint8_t> bytes = in.bytes(in.u64());
    if (n > bytes.size() / key_coding::minEncodedBytes<K>())
      throw CheckpointMismatch("the checkpoint is damaged: a layer's size exceeds its bytes");
    out.resize(static_cast<std::size_t>(n));
    const std::uint8_t* p = bytes.data();
    const std::uint8_t* end = bytes.data() + bytes.size();
    if (!key_coding::decodeChecked<K>(p, end, out.size(), out.data()) || p != end)
      throw CheckpointMismatch("the checkpoint is damaged: a layer's encoding");
  }
  // Whether `k` can be a state of layer `layer`: P holds the marker and layer + 1 design cells,
  // and the key's bytes past the protocol state are zero.
  bool wellFormed(const Key& k, std::size_t layer) const {
    const std::size_t cells = model_.cells();
    std::size_t count = 0;
    for (std::size_t i = 0; i < w_; ++i) {
      const std::size_t base = 64 * i;
      // The bits of word i at and beyond the design's last cell.
      Word outside = ~Word{0};
      if (base < cells) outside = cells - base >= 64 ? 0 : ~Word{0} << (cells - base);
      if ((k[i] & outside) != 0) return false;
      count += static_cast<std::size_t>(__builtin_popcountll(k[i]));
    }
    const std::size_t m = model_.markerIndex();
    if (count != layer + 1 || ((k[m >> 6] >> (m & 63)) & 1u) == 0) return false;
    const auto* tail = reinterpret_cast<const std::uint8_t*>(k.data() + w_);
    for (std::size_t b = model_.protocolBytes(); b < (K - w_) * 8; ++b)
      if (tail[b] != 0) return false;
    return true;
  }

  Stored store(const std::vector<Key>& keys) const;
  void loadStored(const Stored& s, std::vector<Key>& out) const;
  const std::vector<Key>& decodeBlock(std::size_t layer, std::size_t block);
  void reconstruct(const Key& violating, std::size_t layer);
  void exchange(std::vector<std::vector<Key>>& out, std::vector<Key>& incoming,
                DistributedStats& cost);
  void checkpoint(DistributedStats& cost);
  void resume(const std::string& bytes, DistributedStats& cost);
  void checkCurrentLayer(DistributedStats& cost);

  const Model& model_;
  const SearchOptions& options_;
  const DistributedOptions& d_;
  Communicator& comm_;
  int rank_, size_;
  std::size_t w_;
  search::LimitGuard guard_{options_};

  SearchStats stats_;
  std::vector<Stored> stored_;  // layers 0 .. current - 1 (none once the path is known)
  std::vector<Key> current_;    // this rank's share of the layer to expand, sorted
  std::vector<Key> path_;
  bool resumed_ = false;  // the stored layers came from a checkpoint
  std::size_t decodedLayer_ = ~std::size_t{0}, decodedBlock_ = 0;
  std::vector<Key> decoded_;
  std::vector<Key> sortBuffer_;
  // The successors emitted last, direct-mapped: siblings share many successors, and dropping
  // repeats here halves what is sorted and sent (a heuristic; the sort removes what it misses).
  static constexpr int kFilterBits = 14;
  std::vector<Key> filter_ = std::vector<Key>(std::size_t{1} << kFilterBits);
};

template <std::size_t K>
typename Driver<K>::Stored Driver<K>::store(const std::vector<Key>& keys) const {
  Stored s;
  s.bytes.reserve(keys.size() * 3);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = std::min(keys.size(), i + kBlockKeys);
    while (j < keys.size() && sameStructure(keys[j - 1], keys[j])) ++j;
    Block b;
    b.first = keys[i];
    b.count = j - i;
    b.offset = s.bytes.size();
    s.bytes.resize(b.offset + key_coding::maxEncodedBytes<K>(b.count));
    std::uint8_t* end = key_coding::encode<K>(std::span<const Key>(keys.data() + i, b.count),
                                              s.bytes.data() + b.offset);
    b.bytes = static_cast<std::uint64_t>(end - s.bytes.data()) - b.offset;
    s.bytes.resize(b.offset + b.bytes);
    s.blocks.push_back(b);
    i = j;
  }
  s.bytes.shrink_to_fit();
  return s;
}

template <std::size_t K>
void Driver<K>::loadStored(const Stored& s, std::vector<Key>& out) const {
  for (const Block& b : s.blocks) {
    const std::size_t at = out.size();
    out.resize(at + b.count);
    const std::uint8_t* p = s.bytes.data() + b.offset;
    key_coding::decode<K>(p, b.count, out.data() + at);
  }
}

template <std::size_t K>
const std::vector<typename Driver<K>::Key>& Driver<K>::decodeBlock(std::size_t layer,
                                                                 std::size_t block) {
  if (decodedLayer_ == layer && decodedBlock_ == block) return decoded_;
  const Stored& s = stored_[layer];
  const Block& b = s.blocks[block];
  decoded_.resize(b.count);
  const std::uint8_t* p = s.bytes.data() + b.offset;
  key_coding::decode<K>(p, b.count, decoded_.data());
  decodedLayer_ = layer;
  decodedBlock_ = block;
  return decoded_;
}

// Walks back from `violating` (in layer `layer`) the way verifier::explore() does: through the
// first candidate predecessor, in the model's order, whose stored keys lead to the state, the
// least such key. Each rank looks at the candidates it owns; the least candidate index wins.
template <std::size_t K>
void Driver<K>::reconstruct(const Key& violating, std::size_t layer) {
  path_.assign(1, violating);
  Key cur = violating;
  for (std::size_t j = layer; j-- > 0;) {
    // This rank's share of layer j: the candidates it owns.
    const auto lookup = [&](std::size_t at, const Key& candidate) -> std::span<const Key> {
      if (owner(candidate) != rank_) return {};
      const auto decode = [&](std::size_t block) -> const auto& { return decodeBlock(at, block); };
      return search::storedKeysOf(stored_[at].blocks, candidate, decode,
                                  [&](const Key& a, const Key& b) { return structureLess(a, b); });
    };
    std::uint64_t foundIndex = std::numeric_limits<std::uint64_t>::max();
    const Key found = search::predecessorIn(model_, j, cur, lookup, &foundIndex).value_or(Key{});
    std::vector<std::uint8_t> mine;
    putU64(mine, foundIndex);
    for (std::size_t i = 0; i < K; ++i) putU64(mine, found[i]);
    std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
    for (const auto& part : comm_.allGather(mine)) {
      Reader in(part.data(), part.size());
      const std::uint64_t i = in.u64();
      Key k;
      for (std::size_t w = 0; w < K; ++w) k[w] = in.u64();
      if (i < best) best = i, cur = k;
    }
    if (best == std::numeric_limits<std::uint64_t>::max()) {
      // The layers a checkpoint brought are checked for what can be checked without searching
      // them again; one whose layers do not lead to one another was not written by this search.
      if (resumed_)
        throw CheckpointMismatch("the checkpoint is damaged: its layer " + std::to_string(j) +
                                 " holds no predecessor of a state of layer " +
                                 std::to_string(j + 1));
      throw std::logic_error("cairn internal error: a counterexample could not be walked back");
    }
    path_.push_back(cur);
  }
  std::reverse(path_.begin(), path_.end());
}

// One all-to-all round: `out` (per owner, emptied) goes out sorted and deduplicated; what comes
// in is appended to `incoming`.
template <std::size_t K>
void Driver<K>::exchange(std::vector<std::vector<Key>>& out, std::vector<Key>& incoming,
                         DistributedStats& cost) {
  std::vector<std::vector<std::uint8_t>> send(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    auto& keys = out[static_cast<std::size_t>(r)];
    sortUnique(keys);
    if (r == rank_) {
      incoming.insert(incoming.end(), keys.begin(), keys.end());
    } else {
      encodeRun(keys, send[static_cast<std::size_t>(r)]);
    }
    keys.clear();
  }
  std::vector<std::uint8_t> recv;
  std::vector<std::size_t> from;
  comm_.allToAll(send, recv, from);
  ++cost.rounds;
  for (int r = 0; r < size_; ++r) {
    if (r == rank_) continue;
    const std::size_t begin = from[static_cast<std::size_t>(r)],
                      end = from[static_cast<std::size_t>(r) + 1];
    if (begin == end) continue;
    Reader in(recv.data() + begin, end - begin);
    decodeRun(in, incoming);
  }
}

// The checkpoint: the header, the fingerprint, the counts so far and the path when known (the
// same on every rank), then every rank's stored layers and share of the current layer.
template <std::size_t K>
void Driver<K>::checkpoint(DistributedStats& cost) {
  std::vector<std::uint8_t> part;
  putU64(part, stored_.size());
  std::vector<Key> keys;
  for (const Stored& s : stored_) {
    keys.clear();
    loadStored(s, keys);
    encodeRun(keys, part);
  }
  encodeRun(current_, part);
  const auto parts = comm_.gather(part);
  std::uint64_t failed = 0;
  std::exception_ptr error;
  if (rank_ == 0) {
    std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
    putU64(out, kFormat);
    putU64(out, d_.fingerprint.size());
    out.insert(out.end(), d_.fingerprint.begin(), d_.fingerprint.end());
    putU64(out, K);
    putU64(out, stats_.layers);
    putU64(out, stats_.states);
    putU64(out, stats_.protocolStates);
    putU64(out, stats_.transitions);
    for (std::uint64_t v : stats_.violations) putU64(out, v);
    for (std::uint64_t v : stats_.layerStates) putU64(out, v);
    putU64(out, stats_.counterexampleViolations);
    putU64(out, stats_.counterexampleLayer);
    putU64(out, path_.size());
    for (const Key& k : path_)
      for (std::size_t i = 0; i < K; ++i) putU64(out, k[i]);
    putU64(out, parts.size());
    for (const auto& p : parts) {
      putU64(out, p.size());
      out.insert(out.end(), p.begin(), p.end());
    }
    putU64(out, checkpointChecksum({reinterpret_cast<const char*>(out.data()), out.size()}));
    try {
      d_.writeCheckpoint(std::string(out.begin(), out.end()));
    } catch (...) {
      error = std::current_exception();
      failed = 1;
    }
  }
  std::uint64_t flag[1] = {failed};
  comm_.max(flag);
  if (error) std::rethrow_exception(error);
  if (flag[0] != 0) throw PeerFailure("rank 0 could not write the checkpoint");
  ++cost.checkpoints;
}

// Reads a checkpoint back. Everything a crafted file could make impossible is checked before it
// is used (the checksum only catches damage): the counts against each other and against the
// design, every key as a state of its layer, the order and owner of the keys in every part, and
// the counterexample path step by step. So a file this search did not write is refused with a
// CheckpointMismatch that says what is wrong, never an internal error or an allocation out of
// bounds.
template <std::size_t K>
void Driver<K>::resume(const std::string& text, DistributedStats& cost) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(text.data());
  if (text.empty()) throw CheckpointMismatch("the file is empty, not a cairn checkpoint");
  if (text.size() < kMagic.size() + 16 || text.compare(0, kMagic.size(), kMagic) != 0)
    throw CheckpointMismatch("not a cairn checkpoint (its first line is not 'cairn-checkpoint')");
  Reader sum(data + text.size() - 8, 8);
  if (sum.u64() != checkpointChecksum(std::string_view(text).substr(0, text.size() - 8)))
    throw CheckpointMismatch("the checkpoint is truncated or damaged (its checksum differs)");
  Reader in(data + kMagic.size(), text.size() - kMagic.size() - 8);
  const std::uint64_t format = in.u64();
  if (format != kFormat)
    throw CheckpointMismatch("the checkpoint has format " + std::to_string(format) +
                             ", this cairn reads format " + std::to_string(kFormat));
  const auto fp = in.bytes(in.u64());
  if (auto diff = fingerprintDifference(std::string(fp.begin(), fp.end()), d_.fingerprint))
    throw CheckpointMismatch(*diff);
  const auto damaged = [](const std::string& what) {
    return CheckpointMismatch("the checkpoint is damaged: " + what);
  };
  const std::uint64_t width = in.u64();
  if (width != K)
    throw damaged("its keys are " + std::to_string(width) + " words wide, those of this design " +
                  "and rule set " + std::to_string(K));
  const std::size_t cells = model_.cells();
  const std::uint64_t layers = in.u64();
  // Layer L holds structures of L + 1 cells; the search ends after the layer of the whole design.
  if (layers >= cells)
    throw damaged(std::to_string(layers) + " layers done, more than a design of " +
                  std::to_string(cells) + " cells has before its last");
  stats_.layers = static_cast<std::size_t>(layers);
  stats_.states = in.u64();
  stats_.protocolStates = in.u64();
  stats_.transitions = in.u64();
  for (std::uint64_t& v : stats_.violations) v = in.u64();
  stats_.layerStates.resize(stats_.layers);
  std::uint64_t total = 0;
  for (std::uint64_t& v : stats_.layerStates) {
    v = in.u64();
    if (v == 0 || v > stats_.states) throw damaged("a layer's size is 0 or beyond the states");
    total += v;
  }
  if (total != stats_.states) throw damaged("the layer sizes do not add up to the states");
  if (stats_.protocolStates < stats_.states)
    throw damaged("fewer protocol states than partial structures");
  for (std::uint64_t v : stats_.violations)
    if (v > stats_.protocolStates) throw damaged("more violations than states");
  const std::uint64_t mask = in.u64(), cxLayer = in.u64(), pathLength = in.u64();
  if (pathLength == 0) {
    if (mask != 0 || cxLayer != 0) throw damaged("a counterexample's violations without its path");
  } else {
    // Without --explore-all the layer that holds a counterexample ends the search.
    if (!options_.exploreAll) throw damaged("a counterexample path in a search that stops at one");
    if (mask == 0 || mask > 7 || cxLayer >= layers || pathLength != cxLayer + 1)
      throw damaged("its counterexample path does not fit its layers");
  }
  stats_.counterexampleViolations = static_cast<std::uint8_t>(mask);
  stats_.counterexampleLayer = static_cast<std::size_t>(cxLayer);
  path_.resize(static_cast<std::size_t>(pathLength));
  for (std::size_t j = 0; j < path_.size(); ++j) {
    for (std::size_t i = 0; i < K; ++i) path_[j][i] = in.u64();
    bool follows = j == 0 ? path_[0] == model_.initial() : false;
    if (j > 0)
      model_.expand(path_[j - 1], true, [&](const Key& n) { follows = follows || n == path_[j]; });
    if (!wellFormed(path_[j], j) || !follows)
      throw damaged("step " + std::to_string(j) + " of its counterexample path is no attachment");
  }
  if (!path_.empty() && model_.expand(path_.back(), false, [](const Key&) {}).violations != mask)
    throw damaged("its counterexample's last state does not show the violations it names");

  // Every rank's part: its stored layers (none once the path is known), then its share of the
  // current layer, each sorted, each key owned by that part's rank among as many ranks as parts.
  const std::uint64_t parts = in.u64();
  if (parts == 0 || parts > in.remaining() / 16) throw damaged("its number of parts");
  const std::size_t storedLayers = path_.empty() ? stats_.layers : 0;
  std::vector<std::vector<Key>> layersHere(storedLayers + 1);
  std::vector<std::uint64_t> projections(storedLayers + 1, 0), keyCount(storedLayers + 1, 0);
  std::vector<Key> keys;
  for (std::uint64_t r = 0; r < parts; ++r) {
    const auto bytes = in.bytes(in.u64());
    Reader part(bytes.data(), bytes.size());
    if (part.u64() != storedLayers)
      throw damaged("part " + std::to_string(r) + " does not hold " + std::to_string(storedLayers) +
                    " stored layers and the current one");
    for (std::size_t j = 0; j <= storedLayers; ++j) {
      const std::size_t layer = j == storedLayers ? stats_.layers : j;
      keys.clear();
      readRun(part, keys);
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const Key& k = keys[i];
        if (!wellFormed(k, layer))
          throw damaged("a key of layer " + std::to_string(layer) + " is no state of that layer");
        if (i > 0 && !keyLess(keys[i - 1], k))
          throw damaged("the keys of layer " + std::to_string(layer) + " are not in order");
        if (ownerAmong(k, parts) != static_cast<int>(r))
          throw damaged("part " + std::to_string(r) + " holds a key another part owns");
        if (i == 0 || !sameStructure(keys[i - 1], k)) ++projections[j];
        if (ownerAmong(k, static_cast<std::uint64_t>(size_)) == rank_) layersHere[j].push_back(k);
      }
      keyCount[j] += keys.size();
    }
    if (!part.atEnd()) throw damaged("part " + std::to_string(r) + " has bytes beyond its layers");
  }
  if (!in.atEnd()) throw damaged("bytes beyond its parts");
  if (keyCount[storedLayers] == 0) throw damaged("its current layer is empty");
  if (storedLayers > 0) {
    std::uint64_t stored = 0;
    for (std::size_t j = 0; j < storedLayers; ++j) {
      if (projections[j] != stats_.layerStates[j])
        throw damaged("layer " + std::to_string(j) + " holds " + std::to_string(projections[j]) +
                      " partial structures, its count says " +
                      std::to_string(stats_.layerStates[j]));
      stored += keyCount[j];
    }
    if (stored != stats_.protocolStates)
      throw damaged("its stored layers do not hold its protocol states");
  }
  // The marker alone is layer 0 (when the checkpoint holds that layer).
  if (storedLayers > 0 || stats_.layers == 0) {
    if (keyCount[0] != 1) throw damaged("layer 0 is not the marker alone");
    for (const Key& k : layersHere[0])
      if (k != model_.initial()) throw damaged("layer 0 is not the marker alone");
  }
  // Each part is sorted; the keys this rank keeps of several parts are sorted together.
  for (std::size_t j = 0; j < storedLayers; ++j) {
    std::sort(layersHere[j].begin(), layersHere[j].end(), keyLess);
    stored_.push_back(store(layersHere[j]));
    layersHere[j] = {};
  }
  current_ = std::move(layersHere.back());
  std::sort(current_.begin(), current_.end(), keyLess);
  resumed_ = true;
  cost.resumedLayer = stats_.layers;
}

// A resumed current layer must be what the last stored layer leads to: that layer is expanded
// once more (the work of one layer) and its successors compared with the current layer, on every
// rank for the keys it owns. So no key of the layer the search continues from can have been
// added, removed or altered. (Once a counterexample is known under --explore-all the stored
// layers are gone, and the checks of resume() are all there is.)
template <std::size_t K>
void Driver<K>::checkCurrentLayer(DistributedStats& cost) {
  if (stored_.empty()) return;
  std::vector<Key> previous;
  loadStored(stored_.back(), previous);
  std::vector<std::vector<Key>> out(static_cast<std::size_t>(size_));
  std::vector<Key> incoming;
  std::size_t compactAt = std::size_t{1} << 20;
  for (std::size_t i = 0; i < previous.size(); ++i) {
    model_.expand(previous[i], true,
                  [&](const Key& n) { out[static_cast<std::size_t>(owner(n))].push_back(n); });
    if ((i & 4095) == 4095)
      for (auto& bucket : out)
        if (bucket.size() > compactAt) {
          sortUnique(bucket);
          compactAt = std::max(compactAt, 2 * bucket.size());
        }
  }
  previous = {};
  exchange(out, incoming, cost);
  sortUnique(incoming);
  std::array<std::uint64_t, 1> differs = {incoming != current_ ? 1u : 0u};
  comm_.max(differs);
  if (differs[0] != 0)
    throw CheckpointMismatch("the checkpoint is damaged: its layer " +
                             std::to_string(stats_.layers) + " is not what its layer " +
                             std::to_string(stats_.layers - 1) + " leads to");
}

template <std::size_t K>
SearchStats Driver<K>::run(DistributedStats& cost) {
  guard_.restart();
  cost.ranks = size_;
  if (d_.resume) {
    resume(*d_.resume, cost);
    checkCurrentLayer(cost);
  } else {
    const Key initial = model_.initial();
    if (owner(initial) == rank_) current_.push_back(initial);
  }
  const std::size_t first = stats_.layers;
  double lastCheckpoint = 0;
  std::uint64_t peakBytes = 0;
  auto engineBytes = [&](std::size_t more) {
    std::uint64_t b = (current_.size() + more) * sizeof(Key);
    for (const Stored& s : stored_) b += s.bytes.size() + s.blocks.size() * sizeof(Block);
    peakBytes = std::max(peakBytes, b);
    return b;
  };
  auto stopWith = [&](Limit limit, std::size_t layer) {
    stats_.limit = limit;
    stats_.limitLayer = layer;
    if (d_.writeCheckpoint) checkpoint(cost);
  };

  for (std::size_t layer = first;; ++layer) {
    const double layerStart = elapsed();
    // This layer's counts; a projection's keys are all on one rank, hence sums.
    std::uint64_t states = 0;
    for (std::size_t i = 0; i < current_.size(); ++i)
      if (i == 0 || !sameStructure(current_[i - 1], current_[i])) ++states;
    std::array<std::uint64_t, 2> counts = {states, current_.size()};
    comm_.sum(counts);
    // Every rank stops at the same boundary for the same reason: the flags are agreed.
    std::array<std::uint64_t, 4> stop = {
        interrupted() ? 1u : 0u, timeUp() ? 1u : 0u, memoryUp() ? 1u : 0u,
        rank_ == 0 && d_.writeCheckpoint && layer > first &&
                elapsed() - lastCheckpoint >= d_.checkpointEvery
            ? 1u
            : 0u};
    comm_.max(stop);
    if (options_.maxStates != 0 && stats_.states + counts[0] > options_.maxStates) {
      stopWith(Limit::States, layer);
      break;
    }
    if (stop[0] || stop[1] || stop[2]) {
      stopWith(stop[0] ? Limit::Interrupted : stop[1] ? Limit::Time : Limit::Memory, layer);
      break;
    }
    if (stop[3]) {
      checkpoint(cost);
      lastCheckpoint = elapsed();
    }
    if (rank_ == 0)
      guard_.progress([&] {
        return SearchProgress{layer, stats_.states, elapsed(), residentBytes(), stats_.layerStates};
      });

    // Expand this rank's share, exchanging successors in rounds.
    std::vector<std::vector<Key>> out(static_cast<std::size_t>(size_));
    std::vector<Key> incoming;
    std::uint64_t transitions = 0;
    std::array<std::uint64_t, 3> violations{};
    bool violated = false;
    Key least{};
    std::uint8_t leastMask = 0;
    const std::size_t perRound = std::max<std::size_t>(1, d_.roundBytes / sizeof(Key));
    std::size_t next = 0;
    Limit abandoned = Limit::None;
    std::size_t compactAt = 2 * perRound;  // what is received is deduplicated past this size
    for (;;) {
      std::size_t pending = 0;
      for (; next < current_.size() && pending < perRound; ++next) {
        const Key& s = current_[next];
        const bool successors = options_.exploreAll || !violated;
        const StateCheck c = model_.expand(s, successors, [&](const Key& n) {
          Key& seen = filter_[static_cast<std::size_t>(hashOf(n) >> (64 - kFilterBits))];
          if (seen == n) return;
          seen = n;
          out[static_cast<std::size_t>(owner(n))].push_back(n);
          ++pending;
        });
        transitions += c.transitions;
        if (c.violations != 0) {
          for (std::size_t p = 0; p < 3; ++p) violations[p] += (c.violations >> p) & 1u;
          if (!violated || keyLess(s, least)) least = s, leastMask = c.violations;
          violated = true;
        }
        if ((next & 4095) == 4095 && (timeUp() || interrupted() || memoryUp())) {
          ++next;
          break;
        }
      }
      exchange(out, incoming, cost);
      if (incoming.size() > compactAt) {
        sortUnique(incoming);
        compactAt = std::max(compactAt, 2 * incoming.size());
      }
      engineBytes(incoming.size());
      std::array<std::uint64_t, 4> round = {next < current_.size() ? 1u : 0u,
                                            interrupted() ? 1u : 0u, timeUp() ? 1u : 0u,
                                            memoryUp() ? 1u : 0u};
      comm_.max(round);
      if (round[1] || round[2] || round[3]) {
        abandoned = round[1] ? Limit::Interrupted : round[2] ? Limit::Time : Limit::Memory;
        break;
      }
      if (round[0] == 0) break;
    }
    if (abandoned != Limit::None) {
      // The layer is given up; the search stands at its start, as the checkpoint records.
      stopWith(abandoned, layer);
      break;
    }

    std::array<std::uint64_t, 5> sums = {transitions, violations[0], violations[1], violations[2],
                                         violated ? 1u : 0u};
    comm_.sum(sums);
    stats_.transitions += sums[0];
    for (std::size_t p = 0; p < 3; ++p) stats_.violations[p] += sums[1 + p];
    stats_.states += counts[0];
    stats_.protocolStates += counts[1];
    stats_.layerStates.push_back(counts[0]);
    stats_.layers = layer + 1;

    if (sums[4] != 0 && path_.empty()) {
      std::vector<std::uint8_t> mine;
      putU64(mine, violated ? leastMask : 0);
      for (std::size_t i = 0; i < K; ++i) putU64(mine, least[i]);
      bool any = false;
      Key best{};
      std::uint8_t bestMask = 0;
      for (const auto& part : comm_.allGather(mine)) {
        Reader in(part.data(), part.size());
        const auto mask = static_cast<std::uint8_t>(in.u64());
        Key k;
        for (std::size_t i = 0; i < K; ++i) k[i] = in.u64();
        if (mask != 0 && (!any || keyLess(k, best))) any = true, best = k, bestMask = mask;
      }
      stats_.counterexampleViolations = bestMask;
      stats_.counterexampleLayer = layer;
      reconstruct(best, layer);
      if (!options_.exploreAll) {
        cost.layerSeconds.push_back(elapsed() - layerStart);
        break;
      }
      stored_.clear();  // nothing else needs the earlier layers now
    }

    sortUnique(incoming);
    if (path_.empty()) stored_.push_back(store(current_));
    current_ = std::move(incoming);
    engineBytes(0);
    cost.layerSeconds.push_back(elapsed() - layerStart);
    std::array<std::uint64_t, 1> more = {current_.size()};
    comm_.sum(more);
    if (more[0] == 0) break;  // the last layer had no successors
  }

  std::array<std::uint64_t, 3> totals = {comm_.bytesSent(), engineBytes(0), 0};
  for (const Stored& s : stored_) totals[2] += s.bytes.size();
  comm_.sum(totals);
  cost.bytesSent = totals[0];
  stats_.peakMemoryBytes = std::max<std::uint64_t>(totals[1], peakBytes);
  stats_.storedLayerBytes = totals[2];
  // Without symmetry reduction every orbit has one state (what verifier::explore() reports).
  stats_.orbits.states = stats_.states;
  stats_.orbits.protocolStates = stats_.protocolStates;
  stats_.orbits.transitions = stats_.transitions;
  stats_.orbits.violations = stats_.violations;
  stats_.orbits.layerStates = stats_.layerStates;
  stats_.seconds = elapsed();
  return stats_;
}

template <std::size_t K>
Verification runDistributed(const geometry::ShapeMap& design, const DesignMasks& masks,
                            const RuleSet& rules, const SearchOptions& options,
                            const DistributedOptions& d, Communicator& comm,
                            DistributedStats& cost) {
  const StructureModel<K> model(masks, rules);
  Driver<K> driver(model, options, d, comm);
  Verification v;
  v.protocol = rules.protocolBytes() != 0;
  v.stats = driver.run(cost);
  if (!driver.path().empty()) {
    v.verdict = Verdict::Counterexample;
    v.counterexample = counterexampleOf(design, masks, rules, model, driver.path(),
                                        v.stats.counterexampleViolations);
  } else {
    v.verdict = v.stats.limit == Limit::None ? Verdict::Correct : Verdict::Incomplete;
  }
  return v;
}


}  // namespace

std::uint64_t checkpointChecksum(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) h = (h ^ static_cast<std::uint8_t>(c)) * 0x100000001b3ull;
  return h;
}

Verification exploreDistributed(const geometry::ShapeMap& design, const RuleSet& rules,
                                std::string_view rulesName, const SearchOptions& options,
                                const DistributedOptions& distributed, DistributedStats* cost) {
  LocalCommunicator local;
  Communicator& comm = distributed.comm ? *distributed.comm : local;
  DistributedStats ignored;
  DistributedStats& c = cost ? *cost : ignored;
  // A listener is called on the thread that checks each state; here states are checked on
  // every rank, in other processes, so none is called: refused rather than silently ignored.
  if (options.listener)
    throw std::invalid_argument(
        "the distributed search calls no SearchListener: use the layered search (explore) for one");
  const DesignMasks masks(design);
  const std::size_t k = StructureModel<1>::keyWordsFor(design.size(), rules.protocolBytes());
  Verification v = search::withKeyWidth(k, rules.protocolBytes(), design.size(), [&](auto width) {
    return runDistributed<decltype(width)::value>(design, masks, rules, options, distributed, comm,
                                                  c);
  });
  v.rules = std::string(rulesName);
  return v;
}

}  // namespace cairn::verifier
