#!/bin/sh
# No code compares a string with a rule set's, variant's, protocol's or robot algorithm's name
# outside that rule set's or algorithm's own files and the registries: a rule set carries its
# properties in RuleSetInfo (verifier/RuleSet.h), an algorithm in RobotAlgorithmInfo
# (planner/RobotAlgorithms.h), and callers ask those.
#
#   tests/check_name_comparisons.sh [SOURCE_DIR]     exit 0 when none is found, else 1 and the lines
#
# Own files: verifier/rules/ (each rule set and the registry, RuleSets.cpp), planner/protocols/
# (each algorithm), planner/RobotAlgorithms.cpp (their registry). tests/ compares documents with
# the names they must carry, and bench/bench_naive_bfs.cpp is a stand-alone baseline with its own
# three rules, so neither is searched. One comparison with "2" is not a name: the certificate
# format version (verifier/symbolic/Invariant.cpp).
set -u
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root" || exit 2
names='alg1|alg2|alg2-fixed|row|adjacent|physical|1A|1B|1C|2|2-literal'
hits=$(grep -rnE --include='*.cpp' --include='*.h' \
  --exclude-dir=build --exclude-dir='build-*' --exclude-dir=tests --exclude-dir=bench \
  --exclude-dir=.git "(==|!=) *\"($names)\"|\"($names)\" *(==|!=)" . | sed 's|^\./||' |
  grep -vE '^(verifier/rules/|planner/protocols/|planner/RobotAlgorithms\.cpp:)' |
  grep -vE '^verifier/symbolic/Invariant\.cpp:[0-9]+: *if \(words\[1\]\.text == "1" \|\| words\[1\]\.text == "2"\)')
if [ -n "$hits" ]; then
  echo "name comparisons outside the rule sets' and algorithms' own files:"
  echo "$hits"
  exit 1
fi
echo "no name comparisons outside the rule sets' and algorithms' own files"
