// `floatarm reproduce`: regenerates docs/paper-reproduction.md from simulation,
// the scenarios on every core (study::reproduce_paper) with the progress bar.

#include <iostream>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/study/paper_reproduction.hpp"
#include "input_output.hpp"
#include "progress_bar.hpp"

namespace floatarm::server::cli {
namespace {

int run(const ParsedArguments& args) {
  ProgressBar bar("reproducing the paper");
  const study::ReproductionReport report =
      study::reproduce_paper([&bar](int done, int total) { bar.update(done, total); });
  bar.finish();
  const std::string output = args.value("--output").value_or("docs/paper-reproduction.md");
  write_text(output == "-" ? std::nullopt : std::optional<std::string>(output), report.markdown);
  std::cerr << "wrote " << (output == "-" ? "standard output" : output) << ": " << report.scenarios_run
            << " scenarios in " << report.wall_time_s << " s\n";
  return kExitOk;
}

constexpr OptionSpec kOptions[] = {
    {"--output", "FILE", "write the report to FILE (default docs/paper-reproduction.md; - for stdout)"},
};

}  // namespace

const Command& reproduce_command() {
  static const Command command{
      "reproduce",
      "re-run the paper's tables and figures and write docs/paper-reproduction.md",
      "reproduce [--output FILE]",
      "Simulates Tables I-III, the update-timing cases of section 8.2 and Fig. 13, the servoing\n"
      "example of section 8.3 and the formula values of Figs. 14-16, and writes them beside the\n"
      "paper's printed values with a claim-by-claim reading. The scenarios run on every core,\n"
      "with progress on stderr. Run it from the repository root.",
      kOptions,
      0,
      run};
  return command;
}

}  // namespace floatarm::server::cli
