#include "cli/compare_flag.h"

#include <algorithm>
#include <sstream>

#include "cli/args.h"

namespace baryon::cli {

namespace {

bool listed(const std::vector<std::string>& list, const std::string& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
}

std::string joined(const std::vector<std::string>& parts, std::size_t first, std::size_t last,
                   const char* separator) {
    std::string out;
    for (std::size_t i = first; i < last; ++i) out += (i > first ? separator : "") + parts[i];
    return out;
}

std::vector<std::string> split_commas(const std::string& text) {
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
        const std::size_t comma = text.find(',', start);
        parts.push_back(text.substr(start, comma - start));
        if (comma == std::string::npos) return parts;
        start = comma + 1;
    }
}

std::vector<std::string> with(std::vector<std::string> argv, const std::string& flag,
                              const std::string* value) {
    argv.push_back(flag);
    if (value) argv.push_back(*value);
    return argv;
}

}  // namespace

std::vector<HelpOption> options_in_help(const std::string& help) {
    std::vector<HelpOption> options;
    std::istringstream in(help);
    std::string line;
    while (std::getline(in, line)) {
        // An option line: "  --flag VALUE  description" or "  -o, --output FILE  ...". The
        // option column ends at the first two spaces; in it, options are separated by ", ".
        if (line.rfind("  -", 0) != 0) continue;
        std::string column = line.substr(2, line.find("  ", 2) - 2);
        for (std::size_t start = 0; start < column.size();) {
            std::size_t end = column.find(", ", start);
            if (end == std::string::npos) end = column.size();
            const std::string part = column.substr(start, end - start);
            const std::size_t space = part.find(' ');
            const std::string name = part.substr(0, space);
            const bool listed_before =
                std::any_of(options.begin(), options.end(),
                            [&](const HelpOption& o) { return o.name == name; });
            if (!name.empty() && name[0] == '-' && !listed_before)
                options.push_back(HelpOption{name, space != std::string::npos});
            start = end + 2;
        }
    }
    return options;
}

std::vector<std::string> flags_in_help(const std::string& help) {
    std::vector<std::string> flags;
    for (const HelpOption& option : options_in_help(help)) flags.push_back(option.name);
    return flags;
}

std::vector<PanelArgs> expand_compare(const std::vector<std::string>& argv, const std::string& spec,
                                      const std::vector<std::string>& comparable,
                                      const std::vector<std::string>& remove,
                                      const SpanParser& parse, std::size_t max_panels) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
        throw UsageError(
            "--compare: expected FLAG=VALUE,VALUE,... (e.g. shading=flat,phong), got '" + spec +
            "'");
    std::string flag = spec.substr(0, eq);
    if (flag.rfind("--", 0) != 0) flag = "--" + flag;
    if (!listed(comparable, flag)) {
        std::vector<std::string> names;
        for (const std::string& f : comparable) names.push_back(f.substr(2));
        throw UsageError("--compare: '" + spec.substr(0, eq) +
                         "' is not a flag that can be compared; these can: " +
                         joined(names, 0, names.size(), ", "));
    }
    // The command line without --compare and without any earlier use of the flag.
    std::vector<std::string> base;
    for (const ArgSpan& span : parse(argv))
        if (span.flag != flag && !listed(remove, span.flag))
            base.insert(base.end(), argv.begin() + std::ptrdiff_t(span.first),
                        argv.begin() + std::ptrdiff_t(span.first + span.count));

    // A switch parses on its own; a flag with a value does not.
    bool is_switch = true;
    try {
        parse({flag});
    } catch (const UsageError&) {
        is_switch = false;
    }

    const std::string name = flag.substr(2);
    const std::vector<std::string> tokens = split_commas(spec.substr(eq + 1));
    std::vector<PanelArgs> panels;
    for (std::size_t i = 0; i < tokens.size();) {
        if (panels.size() == max_panels)
            throw UsageError("--compare: at most " + std::to_string(max_panels) + " values");
        if (is_switch) {
            if (tokens[i] != "on" && tokens[i] != "off")
                throw UsageError("--compare " + name + ": '" + tokens[i] + "': " + flag +
                                 " is a switch, compare it as " + name + "=off,on");
            PanelArgs panel{tokens[i] == "on" ? with(base, flag, nullptr) : base, flag, tokens[i]};
            parse(panel.argv);  // the other flags may not allow it (a UsageError names why)
            panels.push_back(std::move(panel));
            ++i;
            continue;
        }
        // The fewest comma-separated pieces that make a value the flag's own parser accepts.
        std::string problem;
        bool taken = false;
        for (std::size_t last = i + 1; last <= tokens.size() && !taken; ++last) {
            const std::string value = joined(tokens, i, last, ",");
            std::vector<std::string> panel = with(base, flag, &value);
            try {
                parse(panel);
            } catch (const UsageError& e) {
                problem = e.what();
                continue;
            }
            panels.push_back(PanelArgs{std::move(panel), flag, value});
            i = last;
            taken = true;
        }
        if (!taken) throw UsageError("--compare " + name + ": " + problem);
    }
    return panels;
}

}  // namespace baryon::cli
