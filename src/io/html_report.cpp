// The self-contained report page (see the header): escaped text, inline styles, plots as data: URIs.
#include <gearopt/io/html_report.hpp>

#include <gearopt/io/output.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>

namespace gearopt::io {

namespace {

// Styles for screen and paper: one column that reads on a laptop and prints on A4 without cut plots.
const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #222; max-width: 980px;
       margin: 1.5em auto; padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.6em; margin: 0 0 0.1em 0; }
.subtitle { color: #555; margin: 0 0 1em 0; font-size: 1.1em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #bbb; margin-top: 1.8em; padding-bottom: 0.15em; }
nav { font-size: 0.9em; color: #555; margin: 0.8em 0; }
nav a { color: #1f5fa0; text-decoration: none; margin-right: 0.9em; white-space: nowrap; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 0.9em; }
caption { text-align: left; font-weight: bold; padding: 0.2em 0; }
th, td { border: 1px solid #c8c8c8; padding: 0.2em 0.55em; vertical-align: top; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts td:first-child { color: #555; white-space: nowrap; }
pre { background: #f7f7f7; border: 1px solid #e0e0e0; padding: 0.6em; font-size: 0.82em; overflow-x: auto;
      line-height: 1.25; }
figure { margin: 1em 0 1.5em 0; break-inside: avoid; page-break-inside: avoid; }
figure img { display: block; max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.88em; color: #444; margin-top: 0.3em; }
.warning { background: #fff4e0; border-left: 4px solid #e69500; padding: 0.35em 0.8em; margin: 0.4em 0; }
.missing { background: #f4f4f4; border: 1px dashed #999; padding: 1em; color: #555; }
footer { margin-top: 2.5em; font-size: 0.8em; color: #777; }
@page { size: A4; margin: 14mm; }
@media print {
  body { max-width: none; margin: 0; padding: 0; font-size: 10pt; }
  nav { display: none; }
  h2 { break-after: avoid; page-break-after: avoid; }
  pre { white-space: pre-wrap; font-size: 7.5pt; }
  table { break-inside: auto; }
  tr { break-inside: avoid; }
}
)css";

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                           (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
        out += digits[(v >> 18) & 63], out += digits[(v >> 12) & 63], out += digits[(v >> 6) & 63],
            out += digits[v & 63];
    }
    if (i < bytes.size()) {
        const bool two = i + 1 < bytes.size();
        const unsigned v =
            (static_cast<unsigned char>(bytes[i]) << 16) | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
        out += digits[(v >> 18) & 63], out += digits[(v >> 12) & 63];
        out += two ? digits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

bool read_file(const std::filesystem::path& path, std::string& text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return static_cast<bool>(in) || in.eof();
}

/// ` width="W" height="H"` from the SVG's viewBox (gnuplot's "dynamic" SVGs have no size of their own), so a
/// plot shows at its drawn size, narrower when the page is; "" when there is none.
std::string view_box_size(const std::string& svg) {
    const std::size_t at = svg.find("viewBox=\"");
    if (at == std::string::npos) return "";
    double x = 0, y = 0, w = 0, h = 0;
    if (std::sscanf(svg.c_str() + at + 9, "%lf %lf %lf %lf", &x, &y, &w, &h) != 4 || !(w > 0) || !(h > 0)) return "";
    char b[80];
    std::snprintf(b, sizeof b, " width=\"%.0f\" height=\"%.0f\"", w, h);
    return b;
}

/// Whether a cell reads as a number (right-aligned): a digit, or a sign, "<", "≤", "~" before one.
bool numeric(const std::string& cell) {
    std::size_t i = cell.find_first_not_of(' ');
    if (i == std::string::npos) return false;
    for (const std::string p : {"<", "≤", "~", "−", "-", "+", "±"})
        if (cell.compare(i, p.size(), p) == 0) {
            i += p.size();
            break;
        }
    while (i < cell.size() && cell[i] == ' ') ++i;
    return i < cell.size() && ((cell[i] >= '0' && cell[i] <= '9') || (cell[i] == '.' && i + 1 < cell.size()));
}

void write_table(std::ostringstream& o, const HtmlTable& t, const char* css_class = nullptr, bool align = true) {
    o << "<table" << (css_class ? std::string(" class=\"") + css_class + "\"" : "") << ">\n";
    if (!t.caption.empty()) o << "<caption>" << html_escape(t.caption) << "</caption>\n";
    if (!t.header.empty()) {
        o << "<thead><tr>";
        for (const auto& h : t.header) o << "<th>" << html_escape(h) << "</th>";
        o << "</tr></thead>\n";
    }
    o << "<tbody>\n";
    for (const auto& row : t.rows) {
        o << "<tr>";
        for (std::size_t j = 0; j < row.size(); ++j)
            o << (align && j > 0 && numeric(row[j]) ? "<td class=\"num\">" : "<td>") << html_escape(row[j]) << "</td>";
        o << "</tr>\n";
    }
    o << "</tbody></table>\n";
}

void write_block(std::ostringstream& o, const HtmlBlock& b) {
    switch (b.kind) {
        case HtmlBlock::Kind::paragraph:
            o << "<p>" << html_escape(b.text) << "</p>\n";
            break;
        case HtmlBlock::Kind::preformatted:
            o << "<pre>" << html_escape(b.text) << "</pre>\n";
            break;
        case HtmlBlock::Kind::warning:
            o << "<p class=\"warning\">" << html_escape(b.text) << "</p>\n";
            break;
        case HtmlBlock::Kind::table:
            write_table(o, b.table);
            break;
        case HtmlBlock::Kind::figure: {
            std::string svg;
            o << "<figure>\n";
            if (read_file(b.svg, svg) && svg.find("</svg>") != std::string::npos)
                o << "<img alt=\"" << html_escape(b.text) << "\"" << view_box_size(svg)
                  << " src=\"data:image/svg+xml;base64," << base64(svg) << "\">\n";
            else
                o << "<div class=\"missing\">" << html_escape(b.svg.filename().string())
                  << " was not drawn (gnuplot missing or failed); its script " << html_escape(b.svg.stem().string())
                  << ".gp is in the run's folder.</div>\n";
            o << "<figcaption>" << html_escape(b.text) << " <i>(" << html_escape(b.svg.filename().string())
              << ")</i></figcaption>\n</figure>\n";
            break;
        }
    }
}

}  // namespace

HtmlBlock HtmlBlock::paragraph(std::string text) { return {Kind::paragraph, std::move(text), {}, {}}; }
HtmlBlock HtmlBlock::preformatted(std::string text) { return {Kind::preformatted, std::move(text), {}, {}}; }
HtmlBlock HtmlBlock::warning(std::string text) { return {Kind::warning, std::move(text), {}, {}}; }
HtmlBlock HtmlBlock::table_of(HtmlTable table) { return {Kind::table, {}, std::move(table), {}}; }
HtmlBlock HtmlBlock::figure(std::filesystem::path svg, std::string caption) {
    return {Kind::figure, std::move(caption), {}, std::move(svg)};
}

std::string decimals(double v, int digits) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

std::string html_escape(const std::string& text) {
    std::string s;
    s.reserve(text.size());
    for (char ch : text) {
        switch (ch) {
            case '&':
                s += "&amp;";
                break;
            case '<':
                s += "&lt;";
                break;
            case '>':
                s += "&gt;";
                break;
            case '"':
                s += "&quot;";
                break;
            case '\'':
                s += "&#39;";
                break;
            default:
                s += ch;
        }
    }
    return s;
}

std::string html_report_text(const HtmlReport& r) {
    std::ostringstream o;
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << html_escape(r.title + (r.subtitle.empty() ? "" : " — " + r.subtitle)) << "</title>\n"
      << "<style>" << kStyle << "</style>\n</head>\n<body>\n";
    o << "<header>\n<h1>" << html_escape(r.title) << "</h1>\n";
    if (!r.subtitle.empty()) o << "<p class=\"subtitle\">" << html_escape(r.subtitle) << "</p>\n";
    if (!r.facts.empty()) {
        HtmlTable facts;
        for (const auto& [k, v] : r.facts) facts.rows.push_back({k, v});
        write_table(o, facts, "facts", false);
    }
    o << "</header>\n";
    if (r.sections.size() > 1) {
        o << "<nav>Contents:";
        for (std::size_t i = 0; i < r.sections.size(); ++i)
            o << " <a href=\"#s" << i + 1 << "\">" << i + 1 << ". " << html_escape(r.sections[i].title) << "</a>";
        o << "</nav>\n";
    }
    for (const auto& w : r.warnings) o << "<p class=\"warning\">warning: " << html_escape(w) << "</p>\n";
    for (std::size_t i = 0; i < r.sections.size(); ++i) {
        o << "<section id=\"s" << i + 1 << "\">\n<h2>" << i + 1 << ". " << html_escape(r.sections[i].title)
          << "</h2>\n";
        for (const auto& b : r.sections[i].blocks) write_block(o, b);
        o << "</section>\n";
    }
    o << "<footer>Written by gearopt " << html_escape(GEAROPT_VERSION)
      << ". Every figure in this page comes from the run's own files (JSON, CSV, SVG) in the same folder; "
         "docs/user_guide.md explains them.</footer>\n</body>\n</html>\n";
    return o.str();
}

void write_html_report(const std::filesystem::path& path, const HtmlReport& report) {
    write_text(path, html_report_text(report));
}

HtmlSection files_section(const std::filesystem::path& dir,
                          const std::vector<std::pair<std::string, std::string>>& files) {
    HtmlTable t{"", {"file", "what it holds"}, {}};
    for (const auto& [name, what] : files) {
        std::error_code ec;
        if (std::filesystem::exists(dir / name, ec)) t.rows.push_back({name, what});
    }
    t.rows.push_back({"report.html", "this page: self-contained (plots embedded), printable to PDF from the browser"});
    return {"Files of this run",
            {HtmlBlock::paragraph("Beside this page in the run's folder; each SVG plot has its gnuplot script (.gp) "
                                  "beside it, to restyle the plot."),
             HtmlBlock::table_of(t)}};
}

std::vector<std::pair<std::string, std::string>> run_facts(const std::string& command_line,
                                                           std::vector<std::pair<std::string, std::string>> extra) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm local{};
    localtime_r(&now, &local);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S %Z", &local);
    std::vector<std::pair<std::string, std::string>> f;
    if (!command_line.empty()) f.push_back({"command", command_line});
    for (auto& e : extra) f.push_back(std::move(e));
    f.push_back({"gearopt", std::string("version ") + GEAROPT_VERSION});
    f.push_back({"date", when});
    return f;
}

}  // namespace gearopt::io
