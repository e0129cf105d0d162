// Reading and writing the JSON lines of mrrt_ompl_bench: a small strict reader (objects,
// arrays, numbers, strings, true/false/null), field readers that name the field in their
// errors, and the few writers the results need. Header-only, no dependency beyond the standard
// library (Debian's OMPL brings no JSON library).

#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

struct Json
{
    enum class Kind { Null, Bool, Number, String, Array, Object };
    Kind kind = Kind::Null;
    bool boolean = false;
    double number = 0.0;
    std::string text;  // the string, or for a number its source text
    std::vector<Json> items;
    std::vector<std::pair<std::string, Json>> fields;

    const Json *find(const std::string &key) const
    {
        for (const auto &f : fields)
            if (f.first == key)
                return &f.second;
        return nullptr;
    }
};

class JsonReader
{
public:
    explicit JsonReader(const std::string &s) : s_(s) {}

    Json document()
    {
        Json v = value(0);
        skipSpace();
        if (i_ != s_.size())
            fail("unexpected text after the value");
        return v;
    }

private:
    const std::string &s_;
    std::size_t i_ = 0;

    [[noreturn]] void fail(const std::string &what) const
    {
        throw std::runtime_error("not valid JSON at column " + std::to_string(i_ + 1) + ": " + what);
    }

    void skipSpace()
    {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
            ++i_;
    }

    void expect(char c)
    {
        skipSpace();
        if (i_ >= s_.size() || s_[i_] != c)
            fail(std::string("expected '") + c + "'");
        ++i_;
    }

    void literal(const char *word)
    {
        for (const char *p = word; *p; ++p, ++i_)
            if (i_ >= s_.size() || s_[i_] != *p)
                fail(std::string("expected ") + word);
    }

    Json value(int depth)
    {
        if (depth > 64)
            fail("nested too deeply");
        skipSpace();
        if (i_ >= s_.size())
            fail("unexpected end of line");
        Json v;
        const char c = s_[i_];
        if (c == '{')
        {
            v.kind = Json::Kind::Object;
            ++i_;
            skipSpace();
            if (i_ < s_.size() && s_[i_] == '}')
            {
                ++i_;
                return v;
            }
            for (;;)
            {
                skipSpace();
                if (i_ >= s_.size() || s_[i_] != '"')
                    fail("expected a key");
                std::string key = string();
                expect(':');
                v.fields.emplace_back(std::move(key), value(depth + 1));
                skipSpace();
                if (i_ < s_.size() && s_[i_] == ',')
                {
                    ++i_;
                    continue;
                }
                expect('}');
                return v;
            }
        }
        if (c == '[')
        {
            v.kind = Json::Kind::Array;
            ++i_;
            skipSpace();
            if (i_ < s_.size() && s_[i_] == ']')
            {
                ++i_;
                return v;
            }
            for (;;)
            {
                v.items.push_back(value(depth + 1));
                skipSpace();
                if (i_ < s_.size() && s_[i_] == ',')
                {
                    ++i_;
                    continue;
                }
                expect(']');
                return v;
            }
        }
        if (c == '"')
        {
            v.kind = Json::Kind::String;
            v.text = string();
            return v;
        }
        if (c == 't' || c == 'f')
        {
            v.kind = Json::Kind::Bool;
            v.boolean = c == 't';
            literal(v.boolean ? "true" : "false");
            return v;
        }
        if (c == 'n')
        {
            literal("null");
            return v;
        }
        const std::size_t begin = i_;
        while (i_ < s_.size() && std::string("+-0123456789.eE").find(s_[i_]) != std::string::npos)
            ++i_;
        v.text = s_.substr(begin, i_ - begin);
        char *end = nullptr;
        v.number = std::strtod(v.text.c_str(), &end);
        if (v.text.empty() || end != v.text.c_str() + v.text.size())
            fail("expected a value");
        v.kind = Json::Kind::Number;
        return v;
    }

    static void appendUtf8(std::string &out, unsigned cp)
    {
        if (cp < 0x80)
            out += static_cast<char>(cp);
        else if (cp < 0x800)
        {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
        else
        {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    std::string string()
    {
        ++i_;  // the opening quote
        std::string out;
        while (i_ < s_.size() && s_[i_] != '"')
        {
            char c = s_[i_++];
            if (c != '\\')
            {
                out += c;
                continue;
            }
            if (i_ >= s_.size())
                break;
            c = s_[i_++];
            switch (c)
            {
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'n': out += '\n'; break;
                case 'r': out += '\r'; break;
                case 't': out += '\t'; break;
                case 'u':
                {
                    if (i_ + 4 > s_.size())
                        fail("short \\u escape");
                    // Surrogate pairs come out as two 3-byte sequences: names only, harmless.
                    appendUtf8(out, static_cast<unsigned>(std::stoul(s_.substr(i_, 4), nullptr, 16)));
                    i_ += 4;
                    break;
                }
                default: out += c;  // \" \\ \/
            }
        }
        if (i_ >= s_.size())
            fail("unterminated string");
        ++i_;  // the closing quote
        return out;
    }
};

// Field readers that name the field in their error.
inline double numberField(const Json &obj, const char *key, const double *fallback = nullptr)
{
    const Json *v = obj.find(key);
    if (v == nullptr && fallback != nullptr)
        return *fallback;
    if (v == nullptr || v->kind != Json::Kind::Number || !std::isfinite(v->number))
        throw std::runtime_error(std::string(key) + ": must be a finite number");
    return v->number;
}

inline bool boolField(const Json &obj, const char *key, bool fallback)
{
    const Json *v = obj.find(key);
    if (v == nullptr)
        return fallback;
    if (v->kind != Json::Kind::Bool)
        throw std::runtime_error(std::string(key) + ": must be true or false");
    return v->boolean;
}

inline std::vector<double> numbersField(const Json &obj, const char *key, std::size_t n)
{
    const Json *v = obj.find(key);
    if (v == nullptr || v->kind != Json::Kind::Array || v->items.size() != n)
        throw std::runtime_error(std::string(key) + ": must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto &item : v->items)
    {
        if (item.kind != Json::Kind::Number || !std::isfinite(item.number))
            throw std::runtime_error(std::string(key) + ": must be a list of " + std::to_string(n) +
                                     " finite numbers");
        out.push_back(item.number);
    }
    return out;
}

// --- JSON output -----------------------------------------------------------------------------

inline std::string jsonNumber(double x)
{
    if (!std::isfinite(x))
        return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

inline std::string jsonString(const std::string &s)
{
    std::string out = "\"";
    for (const char c : s)
    {
        if (c == '"' || c == '\\')
            out += '\\', out += c;
        else if (static_cast<unsigned char>(c) < 0x20)
        {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
            out += buf;
        }
        else
            out += c;
    }
    return out + "\"";
}

// The problem's id echoed back as it came (a number keeps its source text).
inline std::string jsonEcho(const Json *v)
{
    if (v == nullptr)
        return "null";
    switch (v->kind)
    {
        case Json::Kind::Number: return v->text;
        case Json::Kind::String: return jsonString(v->text);
        case Json::Kind::Bool: return v->boolean ? "true" : "false";
        default: return "null";
    }
}
