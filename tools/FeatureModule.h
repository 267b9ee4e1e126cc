#pragma once
// The `cairn` binary's feature modules: shared objects built and installed with it that hold a
// feature whose libraries the other commands should not load (the OMPL drop planner,
// tools/DropPlannerModule.cpp; the MPI layer, tools/Mpi.cpp). A command that needs one opens it
// on first use; every other command starts without those libraries.
//
// A module is looked for only where the build and the install put it, relative to the real
// location of the running binary (never the current directory, PATH or LD_LIBRARY_PATH): beside
// the binary (the build tree) and in the install tree's library folder for cairn
// (CAIRN_MODULE_DIR, e.g. ../lib/cairn from bin/).

#include <stdexcept>
#include <string>
#include <vector>

namespace cairn::tools {

// A module that is missing, cannot be loaded, lacks its entry point or belongs to another build:
// a broken installation, not bad input. main() reports it as an error of kind "environment"
// (exit code 2) with this message, which names the module, every place looked and why each
// failed.
class ModuleUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The directories a module is looked for in, first match wins (see the top of this file).
std::vector<std::string> moduleDirectories();

// Opens `fileName` from moduleDirectories() and returns the address of its C symbol `entry`.
// `feature` names the feature in messages ("drop planning"). `global` makes the module's
// symbols, and its libraries', available to libraries loaded after it (Open MPI opens its own
// components, which expect its symbols). A module stays loaded for the life of the process.
// Throws ModuleUnavailable.
void* openModuleEntry(const std::string& feature, const std::string& fileName, const char* entry,
                      bool global);

// As above from one path, for tests. Throws ModuleUnavailable.
void* openModuleEntryAt(const std::string& feature, const std::string& path, const char* entry,
                        bool global);

// openModuleEntry() for a module whose entry returns its table of functions: calls the entry and
// returns the table, which must carry this build's `abi` and pass `complete` (every function
// present). A module from another build fails that check. Throws ModuleUnavailable.
template <class Table>
const Table& openModuleTable(const std::string& feature, const std::string& fileName,
                             const char* entry, bool global, unsigned abi,
                             bool (*complete)(const Table&)) {
  using Entry = const Table* (*)();
  const Table* table =
      reinterpret_cast<Entry>(openModuleEntry(feature, fileName, entry, global))();
  if (!table || table->abi != abi || !complete(*table))
    throw ModuleUnavailable("the module for " + feature + ", " + fileName +
                            ", belongs to another build of cairn; reinstall or rebuild it");
  return *table;
}

}  // namespace cairn::tools
