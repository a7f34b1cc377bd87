// Output folders and files (see the header).
#include <gearopt/io/output.hpp>

#include <gearopt/common/error.hpp>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gearopt::io {

OutputDir::OutputDir(fs::path final_path, fs::path staging) : final_(std::move(final_path)), staging_(std::move(staging)) {}

OutputDir::OutputDir(OutputDir&& o) noexcept : final_(std::move(o.final_)), staging_(std::move(o.staging_)), committed_(o.committed_) {
    o.committed_ = true;  // the moved-from object must not delete the staging folder
}

OutputDir::~OutputDir() {
    if (!committed_) {
        std::error_code ec;
        fs::remove_all(staging_, ec);
    }
}

OutputDir OutputDir::create(const std::optional<std::string>& requested, const std::string& command) {
    fs::path final_path;
    if (requested) {
        final_path = *requested;
        if (fs::exists(final_path)) {
            if (!fs::is_directory(final_path))
                throw input_error("--out", "DIR", final_path.string(), "the rule: must be a folder, not a file");
            if (!fs::is_empty(final_path))
                throw input_error("--out", "DIR", final_path.string(),
                                  "the rule: the folder holds an earlier run; gearopt never overwrites one "
                                  "(choose a new folder or remove it)");
        }
    } else {
        const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
        std::tm tm{};
        localtime_r(&now, &tm);
        std::ostringstream s;
        s << command << "-" << std::put_time(&tm, "%Y%m%d-%H%M%S");
        final_path = fs::path("gearopt-out") / s.str();
        for (int n = 2; fs::exists(final_path); ++n) final_path = fs::path("gearopt-out") / (s.str() + "-" + std::to_string(n));
    }
    fs::path staging = final_path;
    staging += ".partial-" + std::to_string(::getpid());
    std::error_code ec;
    fs::create_directories(staging, ec);
    if (ec) throw InputError("--out: cannot create folder " + staging.string() + ": " + ec.message());
    return OutputDir(final_path, staging);
}

fs::path OutputDir::commit() {
    if (committed_) return final_;
    std::error_code ec;
    if (fs::exists(final_)) fs::remove(final_, ec);  // an empty folder checked in create()
    fs::rename(staging_, final_, ec);
    if (ec) throw std::runtime_error("cannot move " + staging_.string() + " to " + final_.string() + ": " + ec.message());
    committed_ = true;
    return final_;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string CsvTable::str() const {
    std::ostringstream s;
    for (size_t i = 0; i < header.size(); ++i) s << (i ? "," : "") << header[i];
    s << "\n";
    for (const auto& r : rows) {
        for (size_t i = 0; i < r.size(); ++i) s << (i ? "," : "") << r[i];
        s << "\n";
    }
    return s.str();
}

std::string num(double v, int precision) {
    std::ostringstream s;
    s << std::setprecision(precision) << v;
    return s.str();
}

}  // namespace gearopt::io
