#!/usr/bin/env bash
# cmake --install of the build into a temporary prefix: the installed binary runs, the shape
# library and documentation are where the README says, and the installed Python package imports
# with nothing from the build tree on the path.
set -euo pipefail
cmake=$1 build=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
version=$("$prefix/bin/cairn" --version)
[[ $version == "cairn "* ]] || { echo "installed cairn --version printed '$version'"; exit 1; }
for f in share/cairn/shapes/default.shape share/doc/cairn/README.md share/doc/cairn/SPEC.md; do
  [ -f "$prefix/$f" ] || { echo "missing $prefix/$f"; exit 1; }
done
# The installed binary works on the installed shapes, outside the build tree.
(cd "$prefix" && bin/cairn validate share/cairn/shapes/default.shape >/dev/null)

# Neither binary's run path has an empty entry: the loader reads one as the current directory,
# so a library planted where cairn is started from would be loaded (readelf: Debian binutils,
# which the compiler brings).
for bin in "$build/cairn" "$prefix/bin/cairn"; do
  paths=$(readelf -d "$bin" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]$/\2/p')
  case ":$paths:" in
    ::) ;;  # no run path at all
    *::*) echo "$bin: run path '$paths' has an empty entry"; exit 1 ;;
  esac
done

# The feature modules (tools/FeatureModule.h): the binary loads neither OMPL nor Open MPI at
# start-up, the installed one finds its modules under the prefix (run from the prefix, so that
# neither the build tree nor the working directory can supply them), and a missing one is an
# error naming it (exit 2), not a crash.
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
for bin in "$build/cairn" "$prefix/bin/cairn"; do
  needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]$/\1/p' | tr '\n' ' ')
  case " $needed" in
    *" libompl"* | *" libmpi"*) echo "$bin needs '$needed' at start-up"; exit 1 ;;
  esac
done
modules="$prefix/$(cache CMAKE_INSTALL_LIBDIR)/cairn"
[ -f "$modules/cairn-drops.so" ] || { echo "missing $modules/cairn-drops.so"; exit 1; }
for module in "$build"/cairn-*.so "$modules"/cairn-*.so; do
  paths=$(readelf -d "$module" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]$/\2/p')
  case ":$paths:" in
    ::) ;;
    *::*) echo "$module: run path '$paths' has an empty entry"; exit 1 ;;
  esac
done
plan=$(cd "$prefix" && bin/cairn plan share/cairn/shapes/default.shape --rules row --robots 2 --json)
grep -q '"outcome": "ok"' <<<"$plan" || { echo "installed plan printed: $plan"; exit 1; }
grep -q '"ok": true' <<<"$plan" || { echo "installed plan has no planned drop: $plan"; exit 1; }
mv "$modules/cairn-drops.so" "$modules/cairn-drops.so.away"
set +e
missing=$(cd "$prefix" && bin/cairn plan share/cairn/shapes/default.shape --rules row --robots 2 2>&1)
code=$?
set -e
mv "$modules/cairn-drops.so.away" "$modules/cairn-drops.so"
[ "$code" = 2 ] && grep -q "cairn-drops.so" <<<"$missing" ||
  { echo "installed plan without its module exited $code: $missing"; exit 1; }
if [ -f "$build/cairn-mpi.so" ]; then
  [ -f "$modules/cairn-mpi.so" ] || { echo "missing $modules/cairn-mpi.so"; exit 1; }
  mpiexec=$(cache MPIEXEC_EXECUTABLE)
  one=$(cd "$prefix" && bin/cairn verify share/cairn/shapes/default.shape --rules row --json)
  two=$(cd "$prefix" && "$mpiexec" -q -np 2 --oversubscribe --allow-run-as-root bin/cairn verify \
        share/cairn/shapes/default.shape --rules row --mpi --json)
  counts() { grep -E '^  "(states|transitions|verdict)"' <<<"$1"; }
  grep -q '"ranks": 2' <<<"$two" && [ "$(counts "$two")" = "$(counts "$one")" ] ||
    { echo "installed verify --mpi printed: $two"; exit 1; }
  echo "installed modules in $modules: a plan with drops, verify --mpi on 2 ranks"
fi

# The Python package, when the build has it (python/CMakeLists.txt): from the prefix alone, run
# from the prefix so that no source or build folder is found by accident.
site=$(cache CAIRN_PYTHON_INSTALL_DIR)
python=$(cache Python3_EXECUTABLE)
if ls "$build"/python/cairn/_cairn*.so >/dev/null 2>&1; then
  [ -n "$site" ] && [ -d "$prefix/$site/cairn" ] || { echo "no Python package under $prefix/$site"; exit 1; }
  out=$(cd "$prefix" && env -u PYTHONHOME PYTHONPATH="$prefix/$site" PYTHONNOUSERSITE=1 "$python" -c "
import cairn, sys
assert cairn.__file__.startswith('$prefix/'), cairn.__file__
assert not any('$build' in p for p in sys.path if p)
s = cairn.Shape.from_file('share/cairn/shapes/default.shape')
print(cairn.__version__, cairn.verify(s, rules='row').verdict, cairn.plan(s, rules='row', robots=2).ok)")
  # The module plans drops with the planner linked into it (python/CMakeLists.txt).
  [ "$out" = "${version#cairn } correct True" ] || { echo "installed module printed '$out'"; exit 1; }
  echo "installed Python package in $prefix/$site: cairn $out"
fi
echo "installed into $prefix: $version"
