// The public headers stay light (issue 13): toml++, nlohmann-json and CLI11 are parsed only by the .cpp
// files that need them (src/io/toml_reader.hpp, src/io/json_reports.hpp, src/app/), never by a user of
// include/gearopt/.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

TEST_CASE("public headers include neither toml++ nor nlohmann-json nor CLI11", "[io][exact]") {
    const std::vector<std::string> heavy{"toml++/", "toml.hpp", "nlohmann/", "CLI/", "CLI11"};
    const std::filesystem::path root = gearopt::test::source_path("include/gearopt");
    int headers = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        ++headers;
        std::ifstream in(entry.path());
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            std::istringstream words(line);
            std::string directive, target;
            words >> directive >> target;
            if (directive != "#include") continue;
            for (const auto& h : heavy) {
                INFO(entry.path().string() << ":" << number << ": " << line);
                CHECK(target.find(h) == std::string::npos);
            }
        }
    }
    CHECK(headers > 40);  // the walk found the headers (not an empty or wrong folder)
}
