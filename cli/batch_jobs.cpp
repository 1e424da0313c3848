#include "cli/batch_jobs.h"

#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "cli/compare_flag.h"
#include "core/error.h"
#include "scenegraph/io/input_file.h"

namespace baryon::cli {

namespace {

using Json = nlohmann::ordered_json;  // keys in the order written: flags in the order given

constexpr std::size_t kMaxLineBytes = std::size_t(1) << 20;

// What makes a line no job; the message names the key.
class JobError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Each key a job may have, and whether its flag takes a value (else it is a switch).
using Keys = std::map<std::string, bool>;

Keys job_keys(const std::string& render_help) {
    Keys keys;
    for (const HelpOption& option : options_in_help(render_help))
        if (option.name.rfind("--", 0) == 0 && option.name != "--help")
            keys[option.name.substr(2)] = option.takes_value;
    // "scene" is the positional scene file, as the examples write it; render's own
    // --scene N (a glTF file's scene) is "gltf-scene".
    if (keys.erase("scene")) keys["gltf-scene"] = true;
    return keys;
}

std::string flag_of(const std::string& key) {
    return key == "gltf-scene" ? "--scene" : "--" + key;
}

// A flag's value as the command line would carry it: a string as it is, a number as JSON
// writes it (the shortest text that reads back the same, which render parses strictly).
std::string value_text(const Json& value, const std::string& where) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_number()) return value.dump();
    throw JobError(where + ": expected a string or a number, got " + value.type_name());
}

void add_key(const std::string& key, const Json& value, bool takes_value,
             std::vector<std::string>& argv) {
    const std::string flag = flag_of(key);
    if (!takes_value) {
        if (!value.is_boolean())
            throw JobError("'" + key + "': " + flag + " is a switch: true or false, got " +
                           value.type_name());
        if (value.get<bool>()) argv.push_back(flag);
        return;
    }
    if (value.is_boolean())
        throw JobError("'" + key + "': " + flag + " takes a value, not " + value.dump());
    if (!value.is_array()) {
        argv.insert(argv.end(), {flag, value_text(value, "'" + key + "'")});
        return;
    }
    // An array repeats the flag, as --set and --light are repeated on a command line.
    for (std::size_t i = 0; i < value.size(); ++i)
        argv.insert(argv.end(),
                    {flag, value_text(value[i], "'" + key + "'[" + std::to_string(i) + "]")});
}

// Parses `text` and refuses an object with a key twice (JSON leaves it open; a job with two
// "size" keys is a mistake, not the last one winning silently).
Json parse_object(const std::string& text) {
    std::vector<std::set<std::string>> seen;  // the keys of each object being read
    const Json::parser_callback_t check = [&](int, Json::parse_event_t event, Json& parsed) {
        if (event == Json::parse_event_t::object_start) seen.emplace_back();
        if (event == Json::parse_event_t::object_end) seen.pop_back();
        if (event == Json::parse_event_t::key &&
            !seen.back().insert(parsed.get<std::string>()).second)
            throw JobError("the key '" + parsed.get<std::string>() + "' appears twice");
        return true;
    };
    Json job;
    try {
        job = Json::parse(text, check);
    } catch (const Json::parse_error& e) {
        throw JobError(std::string("not JSON: ") + e.what());
    }
    if (!job.is_object())
        throw JobError(std::string("a job is a JSON object, got ") + job.type_name());
    return job;
}

// One line's job: render's arguments and its output, or what is wrong with the line.
void parse_job(const std::string& text, const Keys& keys, BatchJob& job) {
    if (text.find_first_not_of(" \t") == std::string::npos)
        throw JobError("blank line (a job is a JSON object)");
    const Json object = parse_object(text);
    for (const auto& [key, value] : object.items()) {
        if (key == "scene") {
            if (!value.is_string() || value.get<std::string>().empty())
                throw JobError(std::string("'scene': expected a file name, got ") + value.dump());
            // A file named "-x.obj" is still the scene, not a flag, as ./-x.obj is in a shell.
            const std::string scene = value.get<std::string>();
            job.argv.push_back(scene[0] == '-' ? "./" + scene : scene);
            continue;
        }
        const auto found = keys.find(key);
        if (found == keys.end())
            throw JobError("unknown key '" + key + "': render has no " + flag_of(key));
        add_key(key, value, found->second, job.argv);
        if (key == "output") job.output = job.argv.back();
    }
}

// The lines of `path`, each without its newline (and without a '\r' before it).
std::vector<std::string> read_lines(const std::filesystem::path& path, std::size_t max_lines) {
    const std::string where = path.string();
    scene::check_openable(path, where);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(Place{where}, "cannot open");
    std::vector<std::string> lines;
    std::vector<char> buffer(kMaxLineBytes + 2);
    for (;;) {
        in.getline(buffer.data(), std::streamsize(buffer.size()));
        const Place place{where, {}, lines.size() + 1};
        if (in.bad()) throw Error(place, "read error");
        if (in.fail()) {
            if (in.eof() && in.gcount() == 0) break;
            throw Error(place, "longer than " + std::to_string(kMaxLineBytes) + " bytes");
        }
        std::size_t length = std::size_t(in.gcount()) - (in.eof() ? 0 : 1);
        if (std::memchr(buffer.data(), 0, length))
            throw Error(place, "a NUL byte (a JSONL file is text)");
        if (length > 0 && buffer[length - 1] == '\r') --length;
        if (lines.size() == max_lines)
            throw Error(place, "more than " + std::to_string(max_lines) + " jobs");
        lines.emplace_back(buffer.data(), length);
        if (in.eof()) break;
    }
    return lines;
}

// Two jobs writing one file would race for it; the later line is refused, in every shard alike.
void refuse_shared_outputs(std::vector<BatchJob>& jobs) {
    std::map<std::filesystem::path, std::size_t> first_line;
    for (BatchJob& job : jobs) {
        if (job.error) continue;
        std::error_code ec;
        const std::filesystem::path key =
            std::filesystem::absolute(job.output, ec).lexically_normal();
        const auto [it, added] = first_line.emplace(key, job.line);
        if (!added) {
            job.error = "the output " + job.output.string() + " is also line " +
                        std::to_string(it->second) + "'s";
            job.argv.clear();
        }
    }
}

}  // namespace

std::vector<BatchJob> read_batch_jobs(const std::filesystem::path& path,
                                      const std::string& render_help, std::size_t max_jobs) {
    const Keys keys = job_keys(render_help);
    const std::vector<std::string> lines = read_lines(path, max_jobs);
    std::vector<BatchJob> jobs(lines.size());
    for (std::size_t i = 0; i < lines.size(); ++i) {
        BatchJob& job = jobs[i];
        job.index = i;
        job.line = i + 1;
        job.output = "render.png";  // render's default
        try {
            parse_job(lines[i], keys, job);
        } catch (const JobError& e) {
            job.error = e.what();
            job.argv.clear();
        }
    }
    refuse_shared_outputs(jobs);
    return jobs;
}

}  // namespace baryon::cli
