// Output folders and files. A run writes into a staging folder and moves it into place only when it
// succeeded, so a failed run leaves nothing half-written; an earlier run is never overwritten silently.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gearopt::io {

class OutputDir {
public:
    /// `requested` from --out (must not exist or be empty); without it a new folder
    /// ./gearopt-out/COMMAND-YYYYMMDD-HHMMSS[-N] is chosen. Throws InputError when DIR holds files.
    static OutputDir create(const std::optional<std::string>& requested, const std::string& command);

    OutputDir(OutputDir&&) noexcept;
    OutputDir& operator=(OutputDir&&) = delete;
    OutputDir(const OutputDir&) = delete;
    ~OutputDir();  ///< removes the staging folder if commit() was not called

    /// Path of a file inside the (staging) folder.
    std::filesystem::path file(const std::string& name) const { return staging_ / name; }
    /// Moves the staging folder to its final place; returns the final path.
    std::filesystem::path commit();
    const std::filesystem::path& final_path() const { return final_; }

private:
    OutputDir(std::filesystem::path final_path, std::filesystem::path staging);
    std::filesystem::path final_, staging_;
    bool committed_ = false;
};

/// Writes `text` to `path` (throws on I/O failure).
void write_text(const std::filesystem::path& path, const std::string& text);

/// A simple CSV table: header names carry units ("ste_um").
struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    void add(std::vector<std::string> row) { rows.push_back(std::move(row)); }
    std::string str() const;
};

/// Number to text with enough digits to round-trip.
std::string num(double v, int precision = 10);

}  // namespace gearopt::io
