// report.html: one self-contained page per run, to read offline, send to a colleague or print to PDF from
// the browser. No external resource and no script: the styles are in the page, every plot is the run's
// own SVG file embedded as a data: URI, the text is escaped. A report is a title, a few facts (command,
// case, date, version), the run's warnings and a list of sections; a section is a list of blocks
// (paragraphs, preformatted text such as the calculation sheet, tables, figures), in order.
//
// Each command builds its HtmlReport from its summary (io/*_report.hpp) and calls write_html_report; a new
// command (or gearopt bench) does the same with its own sections.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gearopt::io {

struct HtmlTable {
    std::string caption;  ///< above the table (may be empty)
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    /// A cell that reads as a number ("1.4498", "-3 %", "< 0.001") is right-aligned; the first column never.
};

struct HtmlBlock {
    enum class Kind { paragraph, preformatted, table, figure, warning };
    Kind kind = Kind::paragraph;
    std::string text;           ///< the paragraph, the preformatted text, the warning, or the figure's caption
    HtmlTable table;            ///< Kind::table
    std::filesystem::path svg;  ///< Kind::figure: an SVG file, embedded; a missing file shows a note instead

    static HtmlBlock paragraph(std::string text);
    static HtmlBlock preformatted(std::string text);
    static HtmlBlock warning(std::string text);
    static HtmlBlock table_of(HtmlTable table);
    static HtmlBlock figure(std::filesystem::path svg, std::string caption);
};

struct HtmlSection {
    std::string title;
    std::vector<HtmlBlock> blocks;
};

struct HtmlReport {
    std::string title;     ///< the page's <title> and heading, e.g. "gearopt optimize"
    std::string subtitle;  ///< under the heading: the case
    std::vector<std::pair<std::string, std::string>> facts;  ///< the table at the top (command, case file, date, ...)
    std::vector<std::string> warnings;                       ///< shown above the sections
    std::vector<HtmlSection> sections;                       ///< in order, listed in a contents line
};

/// `v` with `digits` decimals (printf "%.*f"), as the report tables print numbers.
std::string decimals(double v, int digits);

/// `text` with &, <, >, " and ' escaped.
std::string html_escape(const std::string& text);

/// The page as text (UTF-8).
std::string html_report_text(const HtmlReport& report);

/// Writes the page to `path` (report.html in the run's folder).
void write_html_report(const std::filesystem::path& path, const HtmlReport& report);

/// The section that lists the run's files: each (name, what it holds) whose file exists in `dir`, in order,
/// with report.html itself last.
HtmlSection files_section(const std::filesystem::path& dir,
                          const std::vector<std::pair<std::string, std::string>>& files);

/// The facts every report starts with: the command line, the gearopt version and the date and time of the
/// run, then `extra` in order.
std::vector<std::pair<std::string, std::string>> run_facts(const std::string& command_line,
                                                           std::vector<std::pair<std::string, std::string>> extra);

}  // namespace gearopt::io
