#pragma once
// Induction whose one-step questions are asked one attached site at a time, and the proof of the
// block protocols (alg2, alg2-fixed) by the relation "each face state is a function of the
// structure" that it makes fast.
//
// The question. An invariant (verifier/symbolic/Invariant.h) is inductive when no step of the
// circuit from a state satisfying it falsifies one of its clauses. The step chooses its site by
// ceil(log2 n) binary inputs (verifier/symbolic/Circuit.h); fixing them to one code c leaves a
// step that attaches at c or at nothing, and the step is inductive exactly when each of these
// 2^k cofactors is (the other inputs, the region inputs, are left free). For one code the
// circuit's gates are simplified by constant propagation and the identities a∧1 = a, a∧a = a,
// a∧¬a = 0; a latch whose next state simplifies to the latch itself keeps its value, and a
// clause all of whose terms keep their value (through definitions whose arguments keep theirs)
// holds after the step because it held before: only the clauses the attachment at c touches are
// asked, in a SAT call that holds only the gates that survive the simplification in their cone.
// A state's face bits are substituted where the invariant itself defines them by the cells: two
// clauses (¬b ∨ t) and (b ∨ ¬t), t a term over cells alone, make b and t equal in every state
// the questions range over, so b is t in the solver (one literal less, and no equivalence for
// the solver to find). Both are exact rewritings of the monolithic question that
// checkInvariant asks: the same answers, the same first failing clause.
//
// Why it is fast on the protocols. The relation R(P, Φ): every face state Φ(q, f) equals F(q, f)
// of the structure P, the row criterion's value (done when the site s across the face holds a
// block, open when s's run across f holds none, corner when a side neighbour of s holds one,
// closed otherwise; verifier/symbolic/Induction.h's face functions). With R substituted the face
// latches disappear from the state before the step, the attachable sites are `row`'s (a face is
// open or corner exactly when `row`'s neighbour agrees), and one attachment changes the faces of
// four lines at most: a step is a few hundred clauses on a few lines' gates instead of every
// clause on the whole circuit. Where R and the cell templates are inductive and exclude every bad
// state, every reachable protocol state is (P, F(P)) with P a reachable structure of `row`, so the
// protocol is as safe as `row` there. The literal alg2 is so on rectangles (a new block's face
// copies f of a neighbour's face that borders the same run: on a rectangle a face toward the
// design's edge has its neighbour's face toward the edge too, so literal and fixed coincide);
// elsewhere it fails, and so does the relation (tests/test_site_split.cpp checks both against
// explicit search on every polyomino of up to 8 cells).
//
// Each code's question is asked first in a small solver over the rows and columns through the
// site and its neighbours (fewer constraints: an UNSAT answer holds for the whole question) and,
// only where that finds a step, again in one solver holding the whole frame, so the answers are
// exact.

#include <cstddef>
#include <functional>
#include <string>

#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::verifier::symbolic {

// checkInvariant's question and answer (Invariant.h: initial, step, bad; the first clause that
// fails, as when each is asked in turn), with the step asked site by site. The state and site
// reported for a failing step may differ from checkInvariant's (any step that falsifies the
// clause). Throws std::runtime_error("time-limit") when the deadline stops it, as checkInvariant.
// With threads > 1 the step question is shared out as proveSiteBySite's is; a failing step is
// then asked again on one thread, so that the clause, state and site reported are the same for
// any number of threads. With threads > 1 the threads take the site codes one at a time from a
// shared counter, and the first to start asks the bad-state questions before its codes (their
// hypothesis is every clause, whatever the step question finds), in solvers that a failing step
// stops unanswered: the answer is the same as when the two are asked in turn.
CertificateCheck checkInvariantSiteBySite(const Circuit& circuit, const geometry::ShapeMap& design,
                                          const Invariant& inv, Deadline& deadline,
                                          unsigned threads = 1);

// Houdini's fixpoint over `candidates` (the greatest subset that holds initially and is
// inductive, so the same survivors as proveByInduction's from the same candidates), each round
// asked site by site, and a proof when it excludes every bad state. With maxRounds, NotProved
// when that many rounds have dropped candidates. Honours every limit of the deadline (status
// Limit).
// With threads > 1, each round's codes are split between that many threads (thread t asks the
// codes t, t + threads, ...): the same survivors and answer for any number of threads.
InductionResult proveSiteBySite(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& candidates, Deadline& deadline,
                                const std::function<void(const std::string&)>& progress = {},
                                std::size_t maxRounds = 0, unsigned threads = 1);

// The relation proof of a protocol circuit: the cell templates (candidateInvariant) and the face
// functions (addFaceFunctionCandidates), proveByInduction's first candidates, all of them
// inductive or NotProved (one round of proveSiteBySite: where some fail, the relation does not
// hold, and proveByInduction's own fixpoint and cube candidates are the next try). The round
// ends at the first step found that falsifies a candidate: one is enough to know that it cannot
// prove, and the time it would take to find the rest is the other engines'. NotProved at once
// for a circuit without face latches. `threads` as for proveSiteBySite (the verdict is the
// same for any number).
InductionResult proveFaceRelation(const Circuit& circuit, const geometry::ShapeMap& design,
                                  Deadline& deadline,
                                  const std::function<void(const std::string&)>& progress = {},
                                  unsigned threads = 1);

}  // namespace cairn::verifier::symbolic
