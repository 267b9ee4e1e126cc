#pragma once
// The one hash set of the explicit searches: open addressing with linear probing over a
// power-of-two table, generic over a key-traits policy that says what a slot holds. Two policies
// cover the searches:
//   - WordKeys<K>: keys of K 64-bit words held in the slots themselves (the layered search's
//     per-bucket deduplication, its hot loop). The zero key is the empty slot: it is never
//     stored (a search key holds at least the marker's bit).
//   - ByteStrings: byte strings of any length held in an arena and numbered 0, 1, 2, ... in
//     insertion order; a slot holds id + 1, and an 8-bit tag of the hash beside it lets most
//     probes skip the arena (the robot-level searches' state sets, through ByteStringSet).
//
// Contract:
//   - What it stores: distinct keys. insert() of a key already present returns the slot that
//     holds it with fresh == false and changes nothing. Which slot a key lands in depends on the
//     insertion order; a caller that needs an order sorts what drainInto() (or insertAllInto())
//     gives it.
//   - Hashes: the caller passes the key's hash (Traits::hash), so that one computed by another
//     thread, or for a prefetch, is not computed again. A key's home slot is the hash's top
//     bits, its tag (for a tagged policy) the low 8.
//   - Growth: an insertion that would take the load past Traits::kLoadNum / kLoadDen doubles the
//     table first (from Traits::kInitialSlots when it has none) and places every key again from
//     its hash. Storage never shrinks: reset(capacity) empties the set and uses the first
//     `capacity` slots of what it has, so a driver that fills and drains one set per bucket
//     allocates for the largest bucket only.
//   - Memory: the table asks the caller's budget, budget(bytes) -> bool, before it allocates
//     more: its slots (and tags), and the buffer in which it holds the keys aside when it grows
//     inside storage it has already. What it asks for it keeps until it is destroyed (a
//     growth into new storage frees the old). When the budget says no, the operation reports
//     it and the set is as it was. memoryBytes() is what the set holds, the policy's own store
//     (the arena, which grows outside the budget) included.
//   - Threads: none of its own. One thread may change a set at a time; const calls may run
//     together while none does.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "verifier/KeyCoding.h"

namespace cairn::verifier::search {

// The budget of a caller that accounts for the set's memory afterwards (memoryBytes()).
struct Unbounded {
  bool operator()(std::size_t) const { return true; }
};

// The onAdd of a caller of HashSet::insertAllInto that wants only the keys.
struct IgnoreAdded {
  template <class Slot>
  void operator()(const Slot&) const {}
};

// Keys of K words in the slots themselves; the zero key is the empty slot.
template <std::size_t K>
struct WordKeys {
  using Key = std::array<Word, K>;
  using Slot = Key;
  static constexpr std::size_t kLoadNum = 1, kLoadDen = 2;
  static constexpr std::size_t kInitialSlots = 64;
  static constexpr bool kTagged = false;

  static Word hash(const Key& k) { return key_coding::hashOf<K>(k); }
  // Word by word, without a branch (std::array's operators go through memcmp).
  static bool isEmpty(const Slot& s) {
    Word a = 0;
    for (std::size_t i = 0; i < K; ++i) a |= s[i];
    return a == 0;
  }
  static bool holds(const Slot& s, const Key& k) {
    Word d = 0;
    for (std::size_t i = 0; i < K; ++i) d |= s[i] ^ k[i];
    return d == 0;
  }
  // \pre k is not the zero key.
  static const Slot& store(const Key& k) { return k; }
  static Word hashOfSlot(const Slot& s) { return hash(s); }
  static constexpr std::uint64_t memoryBytes() { return 0; }
};

// Byte strings by id: one arena of the bytes (with offsets only once two lengths differ, so that
// a machine with fixed-size encodings pays none), about (bytes + 5 / load) bytes a string with
// the table.
class ByteStrings {
 public:
  using Key = std::span<const std::uint8_t>;
  using Slot = std::uint32_t;  // id + 1; 0 is empty
  static constexpr std::size_t kLoadNum = 7, kLoadDen = 10;
  static constexpr std::size_t kInitialSlots = 1024;
  static constexpr bool kTagged = true;

  // 8 bytes at a time through a multiply-xorshift mix (the encodings are short, a few words).
  static std::uint64_t hash(Key bytes);
  static bool isEmpty(Slot s) { return s == 0; }
  bool holds(Slot s, Key bytes) const {
    const Key other = bytesOf(s - 1);
    return other.size() == bytes.size() &&
           (bytes.empty() || std::memcmp(other.data(), bytes.data(), bytes.size()) == 0);
  }
  // Appends the bytes as string number size(), and gives its slot.
  Slot store(Key bytes);
  std::uint64_t hashOfSlot(Slot s) const { return hash(bytesOf(s - 1)); }
  std::uint64_t memoryBytes() const {
    return arena_.capacity() + offsets_.capacity() * sizeof(std::uint64_t);
  }

  std::size_t size() const { return count_; }
  Key bytesOf(std::uint32_t id) const {
    if (!variable_) return {arena_.data() + static_cast<std::size_t>(id) * fixedSize_, fixedSize_};
    return {arena_.data() + offsets_[id],
            static_cast<std::size_t>(offsets_[id + 1] - offsets_[id])};
  }
  std::uint64_t storedBytes() const { return arena_.size(); }
  void clear();

 private:
  std::size_t fixedSize_ = 0;  // the common length while every string has it
  bool variable_ = false;
  std::size_t count_ = 0;
  std::vector<std::uint8_t> arena_;
  std::vector<std::uint64_t> offsets_;  // count_ + 1 entries once variable_
};

template <class Traits>
class HashSet {
 public:
  using Key = typename Traits::Key;
  using Slot = typename Traits::Slot;  // a value-initialized Slot is the empty slot
  struct Found {
    Slot slot;
    bool fresh;  // inserted by this call
  };

  HashSet() = default;
  explicit HashSet(Traits traits) : traits_(std::move(traits)) {}

  const Traits& traits() const { return traits_; }
  std::size_t size() const { return size_; }
  // The slots in use (storage may hold more).
  std::size_t capacity() const { return cap_; }
  // The slots the storage holds: a reset() to at most this many allocates nothing.
  std::size_t storage() const { return slots_.size(); }
  std::uint64_t memoryBytes() const {
    return (slots_.capacity() + held_.capacity()) * sizeof(Slot) + tags_.capacity() +
           traits_.memoryBytes();
  }

  // Empties the table (not the policy's store) and uses `capacity` slots, growing the storage
  // through the budget when it has fewer; false, the table empty at its old capacity, when the
  // budget says no. \pre capacity is a power of two, at least 2.
  template <class Budget = Unbounded>
  bool reset(std::size_t capacity, Budget&& budget = {}) {
    clearTable();
    if (!reserveSlots(capacity, budget)) return false;
    use(capacity);
    return true;
  }

  // Lends the slots in use, capacity() of them, to the caller as scratch: the set is empty from
  // here on, the span's contents are unspecified, and the caller may write any of them until it
  // calls reset(), which clears them (at no cost beyond the clearing it does anyway). No other
  // call may come in between. A driver that fills a set, takes its keys out and then needs a
  // buffer of at most as many slots (a sort's other array) touches no memory for it this way.
  std::span<Slot> lendSlots() {
    lent_ = true;
    size_ = 0;
    return std::span<Slot>(slots_.data(), cap_);
  }

  // \pre h == Traits::hash(key).
  template <class Budget = Unbounded>
  std::optional<Found> insert(const Key& key, std::uint64_t h, Budget&& budget = {}) {
    std::size_t i = 0;
    if (cap_ != 0) {
      const Slot* const slots = slots_.data();
      const std::size_t mask = cap_ - 1;
      for (i = home(h);; i = (i + 1) & mask) {
        const Slot& s = slots[i];
        if (Traits::isEmpty(s)) break;
        if constexpr (Traits::kTagged)
          if (tags_[i] != tagOf(h)) continue;
        if (traits_.holds(s, key)) return Found{s, false};
      }
    }
    if ((size_ + 1) * Traits::kLoadDen > cap_ * Traits::kLoadNum) {
      if (!grow(budget)) return std::nullopt;
      i = freeSlot(h);
    }
    const Slot s = traits_.store(key);
    put(i, s, h);
    return Found{s, true};
  }

  // insert() of every key, each hashed by Traits::hash, with the home slots of the keys a few
  // places ahead prefetched (the table is in the cache, the keys stream from memory); false
  // when the budget refused a growth (the keys before are in the set).
  template <class Budget = Unbounded>
  bool insertAll(std::span<const Key> keys, Budget&& budget = {}) {
    Slot* unused = nullptr;
    IgnoreAdded ignore;
    return insertRun<false>(keys, unused, budget, ignore);
  }

  // insertAll() that also writes each key it adds to the set, in the order it adds them, from
  // `added` on, and returns the end of what it wrote; nullptr when the budget refused a growth
  // (the keys before are in the set, and written). A caller that wants the distinct keys then
  // has them without drainInto(), which reads every slot of a table that is mostly empty; the
  // next reset() empties the slots. Each key added is also passed to onAdd(slot), in the same
  // order: a caller that wants a summary of the distinct keys (what its sort needs) takes it
  // there, while the key is in a register, instead of in a pass of its own. onAdd is copied into
  // the loop and copied back when it ends, so that its state stays in registers; it must not
  // change the set. \pre added has room for keys.size() slots.
  template <class Budget = Unbounded, class OnAdd = IgnoreAdded>
  Slot* insertAllInto(std::span<const Key> keys, Slot* added, Budget&& budget = {},
                      OnAdd&& onAdd = {}) {
    return insertRun<true>(keys, added, budget, onAdd) ? added : nullptr;
  }

  // The slot holding `key`, if any. \pre h == Traits::hash(key).
  std::optional<Slot> find(const Key& key, std::uint64_t h) const {
    if (cap_ == 0) return std::nullopt;
    const std::size_t mask = cap_ - 1;
    for (std::size_t i = home(h);; i = (i + 1) & mask) {
      const Slot& s = slots_[i];
      if (Traits::isEmpty(s)) return std::nullopt;
      if constexpr (Traits::kTagged)
        if (tags_[i] != tagOf(h)) continue;
      if (traits_.holds(s, key)) return s;
    }
  }

  // Writes every occupied slot to `out` in table order, empties the table (not the policy's
  // store) and returns the end of what it wrote. Without a branch, since half the slots are
  // empty in no pattern a predictor could learn: each slot is written at the next free place,
  // which the next occupied one then overwrites. \pre out has room for size() + 1 slots.
  Slot* drainInto(Slot* out) {
    Slot* const slots = slots_.data();
    for (std::size_t i = 0; i < cap_; ++i) {
      *out = slots[i];
      out += !Traits::isEmpty(slots[i]);
      slots[i] = Slot{};
    }
    size_ = 0;
    return out;
  }

 protected:
  Traits& mutableTraits() { return traits_; }
  void clearTable() {
    if (size_ != 0 || lent_) emptySlots();
  }

 private:
  static std::uint8_t tagOf(std::uint64_t h) { return static_cast<std::uint8_t>(h); }
  std::size_t home(std::uint64_t h) const { return static_cast<std::size_t>(h >> shift_); }
  void use(std::size_t capacity) {
    cap_ = capacity;
    shift_ = 64 - std::countr_zero(capacity);
  }
  // Empties the slots in use (every slot beyond them is empty already).
  void emptySlots() {
    std::fill(slots_.begin(), slots_.begin() + static_cast<std::ptrdiff_t>(cap_), Slot{});
    size_ = 0;
    lent_ = false;
  }
  template <class Budget>
  bool reserveSlots(std::size_t capacity, Budget& budget) {
    if (slots_.size() >= capacity) return true;
    const std::size_t more = capacity - slots_.size();
    if (!budget(more * kSlotBytes)) return false;
    slots_.resize(capacity);
    if constexpr (Traits::kTagged) tags_.resize(capacity);
    return true;
  }
  std::size_t freeSlot(std::uint64_t h) const {
    std::size_t i = home(h);
    while (!Traits::isEmpty(slots_[i])) i = (i + 1) & (cap_ - 1);
    return i;
  }
  void put(std::size_t i, const Slot& s, std::uint64_t h) {
    slots_[i] = s;
    if constexpr (Traits::kTagged) tags_[i] = tagOf(h);
    ++size_;
  }
  // Doubles the table, placing every key again from its hash.
  template <class Budget>
  bool grow(Budget& budget) {
    const std::size_t capacity = cap_ == 0 ? Traits::kInitialSlots : 2 * cap_;
    const std::size_t oldCap = cap_;
    if (slots_.size() < capacity) {
      // New storage (the old holds cap_ slots): the keys move over, and the old is freed.
      if (!budget((capacity - slots_.size()) * kSlotBytes)) return false;
      std::vector<Slot> old(capacity);
      std::vector<std::uint8_t> oldTags(Traits::kTagged ? capacity : 0);
      old.swap(slots_);
      oldTags.swap(tags_);
      use(capacity);
      size_ = 0;
      for (std::size_t i = 0; i < oldCap; ++i)
        if (!Traits::isEmpty(old[i])) place(old[i]);
      return true;
    }
    // The storage has the room (a larger table used it before): the keys are held aside, their
    // slots emptied, and placed again.
    if (held_.capacity() < size_) {
      if (!budget((size_ - held_.capacity()) * sizeof(Slot))) return false;
      held_.reserve(size_);
    }
    held_.clear();
    for (std::size_t i = 0; i < oldCap; ++i)
      if (!Traits::isEmpty(slots_[i])) {
        held_.push_back(slots_[i]);
        slots_[i] = Slot{};
      }
    use(capacity);
    size_ = 0;
    for (const Slot& s : held_) place(s);
    return true;
  }
  void place(const Slot& s) {
    const std::uint64_t h = traits_.hashOfSlot(s);
    put(freeSlot(h), s, h);
  }

  // insertAll() and insertAllInto(): with kRecord, each key added is written at `added`, which
  // ends past the last one, and passed to `onAdd`; false when the budget refused a growth.
  template <bool kRecord, class Budget, class OnAdd>
  bool insertRun(std::span<const Key> keys, Slot*& added, Budget& budget, OnAdd& onAdd) {
    constexpr std::size_t kAhead = 8;
    const std::size_t m = keys.size();
    if constexpr (!Traits::kTagged) {
      if (m == 0) return true;
      if (cap_ == 0 && !grow(budget)) return false;
      // The table's fields, and the caller's onAdd, are held in locals: a slot is a run of words,
      // and a store to one may alias a size_t member, so the compiler would reload every field
      // after each insertion. Reloaded only when the table grows. The loop counts down the room
      // left below the load limit, and walks the keys by pointer: with onAdd's state there are
      // about as many values as registers, and any more went to the stack.
      OnAdd fold = onAdd;
      Slot* out = added;
      Slot* slots = slots_.data();
      std::size_t mask = cap_ - 1, room = maxSize() - size_;
      int shift = shift_;
      const Key* const end = keys.data() + m;
      for (const Key* p = keys.data(); p != end; ++p) {
        if (end - p > static_cast<std::ptrdiff_t>(kAhead))
          __builtin_prefetch(&slots[Traits::hash(p[kAhead]) >> shift]);
        const Key& key = *p;
        const std::uint64_t h = Traits::hash(key);
        std::size_t i = static_cast<std::size_t>(h >> shift);
        for (;; i = (i + 1) & mask) {
          if (Traits::isEmpty(slots[i])) break;
          if (traits_.holds(slots[i], key)) goto next;
        }
        if (room == 0) [[unlikely]] {
          size_ = maxSize();
          if (!grow(budget)) {
            added = out;
            onAdd = fold;
            return false;
          }
          slots = slots_.data();
          mask = cap_ - 1;
          shift = shift_;
          room = maxSize() - size_;
          i = freeSlot(h);
        }
        {
          const Slot s = traits_.store(key);
          slots[i] = s;
          if constexpr (kRecord) {
            *out++ = s;
            fold(s);
          }
        }
        --room;
      next:;
      }
      size_ = maxSize() - room;
      added = out;
      onAdd = fold;
      return true;
    }
    for (std::size_t j = 0; j < m; ++j) {
      if (j + kAhead < m && cap_ != 0)
        __builtin_prefetch(&slots_[home(Traits::hash(keys[j + kAhead]))]);
      const std::optional<Found> f = insert(keys[j], Traits::hash(keys[j]), budget);
      if (!f) return false;
      if constexpr (kRecord)
        if (f->fresh) {
          *added++ = f->slot;
          onAdd(f->slot);
        }
    }
    return true;
  }
  // The most keys the table holds at its load limit: an insertion into a set of `size` keys grows
  // the table, (size + 1) * kLoadDen > cap * kLoadNum, exactly when size is at least this.
  std::size_t maxSize() const { return cap_ * Traits::kLoadNum / Traits::kLoadDen; }

  static constexpr std::size_t kSlotBytes = sizeof(Slot) + (Traits::kTagged ? 1 : 0);
  Traits traits_;
  std::vector<Slot> slots_;         // the first cap_ in use, every other one empty
  std::vector<std::uint8_t> tags_;  // beside slots_, for a tagged policy
  std::vector<Slot> held_;          // the keys while the table grows in its storage
  std::size_t cap_ = 0, size_ = 0;
  int shift_ = 64;
  bool lent_ = false;  // lendSlots() gave the slots in use away: reset() clears them
};

// A set of byte strings numbered 0, 1, 2, ... in insertion order (the robot-level searches'
// state sets). Ids are dense and never change.
class ByteStringSet : private HashSet<ByteStrings> {
 public:
  using Bytes = std::span<const std::uint8_t>;
  // The id of `bytes`, and whether it was new.
  std::pair<std::uint32_t, bool> insert(Bytes bytes) { return insert(bytes, hashOf(bytes)); }
  std::optional<std::uint32_t> find(Bytes bytes) const { return find(bytes, hashOf(bytes)); }
  // The same with the bytes' hashOf computed already (by another thread).
  std::pair<std::uint32_t, bool> insert(Bytes bytes, std::uint64_t hash) {
    const Found f = *HashSet::insert(bytes, hash);
    return {f.slot - 1, f.fresh};
  }
  std::optional<std::uint32_t> find(Bytes bytes, std::uint64_t hash) const {
    const auto s = HashSet::find(bytes, hash);
    if (!s) return std::nullopt;
    return *s - 1;
  }
  static std::uint64_t hashOf(Bytes bytes) { return ByteStrings::hash(bytes); }
  std::size_t size() const { return traits().size(); }
  Bytes bytesOf(std::uint32_t id) const { return traits().bytesOf(id); }
  // The bytes of every string (the arena without the table).
  std::uint64_t storedBytes() const { return traits().storedBytes(); }
  using HashSet::capacity;
  using HashSet::memoryBytes;
  // Forgets every string; ids start at 0 again. The storage stays for the next use.
  void clear() {
    clearTable();
    mutableTraits().clear();
  }
};

}  // namespace cairn::verifier::search
