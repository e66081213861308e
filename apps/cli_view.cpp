#include "cli_view.h"

#include <filesystem>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/view/page.h"

namespace facet::cli {

void add_html_option(CLI::App& sub, std::string& page) {
  sub.add_option("--html", page,
                 "Also write a self-contained HTML page of the result (see `facet view`)");
}

void check_result_page(const std::string& command, const std::string& page) {
  if (page.empty()) return;
  if (command == "view")
    throw InputError("--html: `facet view` writes its page to -o already; leave out --html");
  if (command == "zome info")
    throw InputError("--html: `facet zome info` prints the system's tables and has no model to show");
  check_output_path(page);
  if (!view::viewer_available())
    throw InputError(page + ": this facet was built without npm, so the page's script is missing "
                     "(install npm, reconfigure and rebuild)");
}

void write_result_page(const std::string& page, json& report) {
  view::Scene scene;
  view::ViewOptions options;
  view::add_report(scene, report, std::filesystem::current_path(), options);
  if (scene.layers.empty())
    throw InputError(page + ": the result of `facet " + report.value("command", std::string()) +
                     "` has nothing to show (no mesh, frame or model written)");
  scene.title = std::filesystem::path(page).stem().string();
  view::write_page(scene, page);
  record_output(report, page);
}

}  // namespace facet::cli
