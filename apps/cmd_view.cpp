// `facet view RESULT... -o page.html` (issue #21): one self-contained HTML page of results.
#include <filesystem>
#include <memory>

#include "cli.h"
#include "facet/view/page.h"

namespace facet {
namespace {

struct ViewCli {
  std::vector<std::string> results;
  std::string output;
  view::ViewOptions options;
  bool no_input = false;
  cli::CommonOptions common;
};

void register_view(CLI::App& app) {
  auto opts = std::make_shared<ViewCli>();
  auto* sub = app.add_subcommand(
      "view", "Write a self-contained HTML page of results (3D view, colour maps, figures)");
  sub->footer(
      "RESULT: a command's --report JSON, a space-frame folder, a mesh file (OBJ/OFF/PLY/STL)\n"
      "or a Zome model (.zome.json/.vef/.mesh.json). The page opens offline in any browser.\n"
      "Examples:\n"
      "  facet view out/quad-grid.planarize.json -o quad-grid.html\n"
      "  facet view out/spaceframe-hemisphere -o frame.html\n"
      "  facet view bunny.zome.json -o bunny.html");
  sub->add_option("results", opts->results, "Results to show")->required();
  sub->add_option("-o,--output", opts->output, "The HTML page to write")->required();
  sub->add_option("--title", opts->options.title, "Page title (default: the first result's name)");
  sub->add_flag("--no-input", opts->no_input, "Leave out the reports' input meshes");
  sub->add_option("--max-figures", opts->options.max_figures, "Rows of the figures table")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cli::add_common_options(*sub, opts->common);
  sub->callback([opts] {
    cli::run("view", opts->common, [&](json& report) {
      cli::check_outputs({opts->output});
      opts->options.show_input = !opts->no_input;
      std::vector<std::filesystem::path> results(opts->results.begin(), opts->results.end());
      auto progress = cli::stderr_progress("view", opts->common);
      const view::Scene scene = view::build_scene(results, opts->options, progress);
      const view::PageInfo info = view::write_page(scene, opts->output);
      report["results"] = opts->results;
      report["options"] = {{"title", scene.title}, {"show_input", opts->options.show_input},
                           {"max_figures", opts->options.max_figures}};
      report["page"] = info.to_json();
      cli::record_output(report, opts->output);
      cli::say(opts->common, opts->output + ": " + std::to_string(info.layers) + " layers, " +
                                 std::to_string(info.elements) + " elements, " +
                                 std::to_string(info.bytes / 1024) + " KiB");
      return 0;
    });
  });
}

cli::CommandRegistrar registrar(90, &register_view);

}  // namespace
}  // namespace facet
