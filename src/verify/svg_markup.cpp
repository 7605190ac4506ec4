// An SVG's markup against what the generator writes (Cairo's SVG surface):
// the elements, attributes and style properties it uses, nothing else.
// What librsvg renders is proved; a browser or a print driver also honours
// what librsvg ignores or renders otherwise (CSS rules and @media, scripts,
// foreignObject, style sheets, external references, filters), so a file
// holding any of it is refused rather than passed on librsvg's word.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>

#include "chromatag/verify.hpp"
#include "verify/files.hpp"

namespace chromatag::verify {
namespace {

const std::set<std::string, std::less<>> kElements = {"svg", "metadata", "defs", "g", "symbol", "path", "rect", "use"};
const std::set<std::string, std::less<>> kAttributes = {"xmlns", "xmlns:xlink", "width", "height", "viewBox", "version", "id",
                                                        "d",     "style",       "overflow", "x",   "y",       "xlink:href"};
const std::set<std::string, std::less<>> kStyles = {"fill", "fill-opacity", "fill-rule", "stroke"};

class Scanner {
public:
    Scanner(const std::string& svg, const std::filesystem::path& path) : s_(svg), where_(path.string() + ": ") {}

    void run() {
        skip_declaration();
        std::vector<std::string> open;
        while (at_ < s_.size()) {
            if (s_[at_] != '<') {
                text(open);
                continue;
            }
            if (starts("<!--")) {
                const std::size_t end = s_.find("-->", at_ + 4);
                if (end == std::string::npos) fail("a comment that never ends");
                at_ = end + 3;
            } else if (starts("<!") || starts("<?")) {
                fail("markup the generator never writes (" + excerpt() + "): a DOCTYPE, CDATA or processing instruction");
            } else if (starts("</")) {
                at_ += 2;
                const std::string name = word();
                if (open.empty() || open.back() != name) fail("a closing </" + name + "> that closes no open element");
                open.pop_back();
                spaces();
                expect('>');
            } else {
                ++at_;
                const std::string name = word();
                if (!kElements.count(name)) fail("an element <" + name + ">, which the generator never writes" + kWhy);
                if (open.empty() != (name == "svg")) fail("an element <" + name + "> where the generator writes none");
                if (!open.empty() && open.back() == "metadata") fail("an element inside <metadata>");
                attributes(name);
                if (starts("/>")) at_ += 2;
                else expect('>'), open.push_back(name);
            }
        }
        if (!open.empty()) fail("<" + open.back() + "> is never closed");
    }

private:
    static constexpr const char* kWhy = " (a browser or printer may render it unlike librsvg, which the check uses)";

    [[noreturn]] void fail(const std::string& what) const { throw ReadError(where_ + "refused: " + what); }
    bool starts(const char* p) const { return s_.compare(at_, std::strlen(p), p) == 0; }
    std::string excerpt() const { return s_.substr(at_, std::min<std::size_t>(20, s_.find('>', at_) - at_ + 1)); }
    void spaces() {
        while (at_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[at_]))) ++at_;
    }
    void expect(char c) {
        if (at_ >= s_.size() || s_[at_] != c) fail(std::string("malformed markup, '") + c + "' expected at byte " + std::to_string(at_));
        ++at_;
    }
    std::string word() {
        const std::size_t from = at_;
        while (at_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[at_])) || std::strchr(":-_.", s_[at_]))) ++at_;
        if (at_ == from) fail("malformed markup at byte " + std::to_string(from));
        return s_.substr(from, at_ - from);
    }

    void skip_declaration() {
        if (starts("\xEF\xBB\xBF")) at_ += 3;
        if (!starts("<?xml ")) return;
        const std::size_t end = s_.find("?>", at_);
        if (end == std::string::npos) fail("an XML declaration that never ends");
        at_ = end + 2;
    }

    // Character data: the manifest's inside <metadata>, white space elsewhere.
    void text(const std::vector<std::string>& open) {
        const std::size_t end = std::min(s_.find('<', at_), s_.size());
        const bool in_metadata = !open.empty() && open.back() == "metadata";
        for (std::size_t i = at_; i < end; ++i) {
            if (!in_metadata && !std::isspace(static_cast<unsigned char>(s_[i]))) fail("text outside <metadata> (" + excerpt() + ")");
            if (s_[i] == '&') entity(i);
        }
        at_ = end;
    }

    // Only XML's own entities and character references: a DOCTYPE's would
    // be expanded into markup.
    void entity(std::size_t i) const {
        static const char* kNamed[] = {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"};
        for (const char* e : kNamed)
            if (s_.compare(i, std::strlen(e), e) == 0) return;
        std::size_t j = i + 1;
        if (j < s_.size() && s_[j] == '#') {
            ++j;
            const bool hex = j < s_.size() && s_[j] == 'x';
            j += hex;
            const std::size_t digits = j;
            while (j < s_.size() && (hex ? std::isxdigit(static_cast<unsigned char>(s_[j])) : std::isdigit(static_cast<unsigned char>(s_[j])))) ++j;
            if (j > digits && j < s_.size() && s_[j] == ';') return;
        }
        fail("an entity reference (" + s_.substr(i, std::min<std::size_t>(12, s_.size() - i)) + ") XML does not define");
    }

    void attributes(const std::string& element) {
        for (;;) {
            spaces();
            if (at_ >= s_.size() || s_[at_] == '>' || s_[at_] == '/') return;
            const std::string name = word();
            if (!kAttributes.count(name)) fail("an attribute " + name + "=\"...\" on <" + element + ">, which the generator never writes" + kWhy);
            spaces();
            expect('=');
            spaces();
            if (at_ >= s_.size() || (s_[at_] != '"' && s_[at_] != '\'')) fail("an attribute value without quotes");
            const char quote = s_[at_++];
            const std::size_t end = s_.find(quote, at_);
            if (end == std::string::npos) fail("an attribute value that never ends");
            const std::string value = s_.substr(at_, end - at_);
            for (std::size_t i = 0; i < value.size(); ++i)
                if (value[i] == '&') entity(at_ + i);
                else if (value[i] == '<') fail("a '<' inside an attribute value");
            at_ = end + 1;
            check_value(element, name, value);
        }
    }

    void check_value(const std::string& element, const std::string& name, const std::string& value) const {
        if (name == "xmlns" && value != "http://www.w3.org/2000/svg") fail("a default namespace other than SVG's: " + value);
        if (name == "xmlns:xlink" && value != "http://www.w3.org/1999/xlink") fail("an xlink prefix bound to " + value);
        if (name == "xlink:href" && (value.empty() || value[0] != '#')) fail("a reference outside the file: " + value);
        if (name == "style") style(element, value);
    }

    // "property: value; ...": the properties Cairo writes, with plain values.
    void style(const std::string& element, const std::string& css) const {
        std::size_t from = 0;
        while (from < css.size()) {
            const std::size_t end = std::min(css.find(';', from), css.size());
            const std::string item = css.substr(from, end - from);
            from = end + 1;
            const std::size_t colon = item.find(':');
            std::string property = item.substr(0, colon);
            property.erase(std::remove_if(property.begin(), property.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }),
                           property.end());
            if (property.empty() && colon == std::string::npos) continue;
            if (!kStyles.count(property)) fail("a style property '" + property + "' on <" + element + ">, which the generator never writes" + kWhy);
            const std::string value = colon == std::string::npos ? "" : item.substr(colon + 1);
            for (const char c : value)
                if (!std::isalnum(static_cast<unsigned char>(c)) && !std::strchr(" %.,()-", c))
                    fail("a style value '" + value + "' for " + property + " the generator never writes" + kWhy);
            if (value.find("url") != std::string::npos) fail("a style value referring elsewhere: " + value);
        }
    }

    const std::string& s_;
    const std::string where_;
    std::size_t at_ = 0;
};

}  // namespace

void check_svg_markup(const std::string& svg, const std::filesystem::path& path) { Scanner(svg, path).run(); }

}  // namespace chromatag::verify
