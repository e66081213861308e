#pragma once
// --html PAGE on every command (issue #21): after a command succeeded, the page of its result is
// made from the report's "files_written", its input and the report itself (src/view).
#include <CLI/CLI.hpp>
#include <string>

#include "facet/core/report.h"

namespace facet::cli {

/// Adds --html PAGE to a subcommand.
void add_html_option(CLI::App& sub, std::string& page);

/// Before the work: throws InputError when `--html PAGE` cannot be honoured: the viewer script
/// was not built, the command has no result to show (`view` writes a page already, `zome info`
/// prints tables), or PAGE cannot be written (check_output_path). Empty page: no check.
void check_result_page(const std::string& command, const std::string& page);

/// Writes the page of `report`'s result to `page` and records it in report["files_written"].
/// Throws InputError when there is nothing to show or the viewer script was not built.
void write_result_page(const std::string& page, json& report);

}  // namespace facet::cli
