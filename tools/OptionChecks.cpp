#include "tools/OptionChecks.h"

namespace cairn::tools {

namespace {

constexpr const char* kWholeNumberValidator = "whole-number";

}  // namespace

CLI::Validator finiteNumber(double lo, double hi, bool openLow) {
  return CLI::Validator(
      [lo, hi, openLow](std::string& text) { return finiteNumberProblem(text, lo, hi, openLow); },
      "NUMBER in " + rangeText(lo, hi, openLow));
}

CLI::Validator wholeNumber(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator([lo, hi](std::string& text) { return wholeNumberProblem(text, lo, hi); },
                        "INTEGER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]")
      .name(kWholeNumberValidator);
}

void guardIntegerOptions(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    guardIntegerOptions(*sub);
    for (CLI::Option* opt : sub->get_options()) {
      const std::string type = opt->get_type_name();
      const std::string base = type.substr(0, type.find(':'));
      if (base != "INT" && base != "UINT") continue;
      try {
        opt->get_validator(kWholeNumberValidator);
        continue;  // the option states its own range
      } catch (const CLI::OptionNotFound&) {
      }
      opt->check(wholeNumber(0, base == "INT" ? maxOf<int>() : maxOf<std::uint64_t>()));
    }
  }
}

CLI::Validator probability() { return finiteNumber(0, 1); }

CLI::Validator seconds(bool positive) { return finiteNumber(0, service::kMaxSeconds, positive); }

}  // namespace cairn::tools
