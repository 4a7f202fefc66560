#include "verve/diag/diagnostics.h"

#include <algorithm>
#include <ostream>

namespace verve::diag {

std::string_view severity_name(Severity s) {
    switch (s) {
        case Severity::Error: return "error";
        case Severity::Warning: return "warning";
        case Severity::Info: return "info";
        case Severity::Hint: return "hint";
    }
    return "error";
}

std::string format(const Diagnostic& d) {
    std::string out = d.file.empty() ? std::string("<input>") : d.file;
    out += ": ";
    out += severity_name(d.severity);
    out += "[" + d.code + "]: ";
    if (!d.pointer.empty()) {
        out += d.pointer + " ";
    } else if (d.offset) {
        out += "byte " + std::to_string(*d.offset) + ": ";
    }
    out += d.message;
    return out;
}

void print(std::ostream& out, const Diagnostic& d) {
    out << format(d) << '\n';
}

Diagnostic error(std::string code, std::string file, std::string message) {
    return error(std::move(code), std::move(file), std::string(), std::move(message));
}

Diagnostic error(std::string code, std::string file, std::string pointer, std::string message) {
    return Diagnostic{std::move(code),    Severity::Error, std::move(file),
                      std::move(pointer), std::nullopt,    std::move(message)};
}

Diagnostic to_diagnostic(const Error& e, std::string_view tool) {
    Diagnostic d = error(e.code, e.file.empty() ? std::string(tool) : e.file, e.message);
    d.offset = e.offset;
    return d;
}

std::string pointer_token(std::string_view token) {
    std::string out;
    for (char c : token) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

void Reporter::add(Diagnostic d) {
    diagnostics_.push_back(std::move(d));
}

void Reporter::error(std::string code, std::string file, std::string pointer, std::string message) {
    add(diag::error(std::move(code), std::move(file), std::move(pointer), std::move(message)));
}

void Reporter::warning(std::string code, std::string file, std::string pointer, std::string message) {
    add(Diagnostic{std::move(code), Severity::Warning, std::move(file), std::move(pointer), std::nullopt,
                   std::move(message)});
}

std::size_t Reporter::count(Severity s) const {
    return static_cast<std::size_t>(
        std::count_if(diagnostics_.begin(), diagnostics_.end(), [s](const Diagnostic& d) { return d.severity == s; }));
}

void Reporter::print(std::ostream& out) const {
    for (const Diagnostic& d : diagnostics_) diag::print(out, d);
}

}  // namespace verve::diag
