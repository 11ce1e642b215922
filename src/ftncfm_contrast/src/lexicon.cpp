#include "ftncfm_contrast/lexicon.h"

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftncfm_contrast/tokenizer.h"

namespace ftncfm {
namespace contrast {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& origin, const std::string& section,
                       const std::string& what) {
  throw LexiconError("lexicon " + origin + (section.empty() ? "" : ", section '" + section + "'") +
                     ": " + what);
}

// A phrase key in parser form; an entry that normalizes to nothing is a data error, not a no-op.
std::string key(const std::string& raw, const std::string& origin, const std::string& section) {
  const std::string k = normalizePhrase(raw);
  if (k.empty()) fail(origin, section, "entry '" + raw + "' has no words");
  return k;
}

std::string stringValue(const json& v, const std::string& origin, const std::string& section,
                        const std::string& what) {
  if (!v.is_string() || v.get<std::string>().empty())
    fail(origin, section, what + " must be a non-empty string");
  return v.get<std::string>();
}

void readList(const json& j, std::set<std::string>& out, const std::string& origin,
              const std::string& section) {
  if (!j.is_array()) fail(origin, section, "must be a list of strings");
  for (const auto& v : j)
    out.insert(key(stringValue(v, origin, section, "each entry"), origin, section));
}

// How a key or value is read: a phrase is normalized like instruction text ("Left-hand" ->
// "left hand"); a name is an identifier kept verbatim ("pick_place", "*").
enum class Form { kPhrase, kName };

std::string read(const std::string& raw, Form form, const std::string& origin,
                 const std::string& section) {
  if (form == Form::kPhrase) return key(raw, origin, section);
  if (raw.empty()) fail(origin, section, "an empty name");
  return raw;
}

// A mapping surface -> canonical; a plain list maps each entry to itself.
void readMap(const json& j, std::map<std::string, std::string>& out, const std::string& origin,
             const std::string& section, Form key_form, Form value_form) {
  if (j.is_array()) {
    for (const auto& v : j) {
      const std::string k =
          read(stringValue(v, origin, section, "each entry"), key_form, origin, section);
      out[k] = k;
    }
    return;
  }
  if (!j.is_object()) fail(origin, section, "must be an object (entry -> canonical) or a list");
  for (const auto& [raw, v] : j.items()) {
    const std::string value = stringValue(v, origin, section, "the value of '" + raw + "'");
    out[read(raw, key_form, origin, section)] = read(value, value_form, origin, section);
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LexiconError("lexicon " + path + ": cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

const std::vector<std::string>& Lexicon::dataFileNames() {
  static const std::vector<std::string> names = {"verbs.json", "relations.json", "nouns.json",
                                                 "attributes.json", "function_words.json"};
  return names;
}

Lexicon Lexicon::load(const std::string& dir) {
  Lexicon lexicon;
  for (const auto& name : dataFileNames()) lexicon.mergeFile(dir + "/" + name);
  return lexicon;
}

void Lexicon::mergeFile(const std::string& path) { mergeJsonText(readFile(path), path); }

void Lexicon::mergeJsonText(const std::string& text, const std::string& origin) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    fail(origin, "", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(origin, "", "the top level must be an object of sections");

  using Reader = std::function<void(const json&, const std::string&)>;
  auto list = [&](std::set<std::string>& out) -> Reader {
    return [&out, &origin](const json& j, const std::string& s) { readList(j, out, origin, s); };
  };
  auto map = [&](std::map<std::string, std::string>& out, Form k, Form v) -> Reader {
    return [&out, &origin, k, v](const json& j, const std::string& s) {
      readMap(j, out, origin, s, k, v);
    };
  };
  const std::map<std::string, Reader> readers = {
      {"about", [](const json&, const std::string&) {}},
      {"verbs",
       [&](const json& j, const std::string& s) {
         if (!j.is_object()) fail(origin, s, "must be an object (phrase -> {action, ...})");
         for (const auto& [raw, v] : j.items()) {
           if (!v.is_object()) fail(origin, s, "'" + raw + "' must be an object");
           VerbEntry e;
           e.action =
               stringValue(v.value("action", json()), origin, s, "the action of '" + raw + "'");
           if (v.contains("relation"))
             e.relation = stringValue(v["relation"], origin, s, "the relation of '" + raw + "'");
           if (v.contains("action_by_relation"))
             readMap(v["action_by_relation"], e.action_by_relation, origin, s, Form::kName,
                     Form::kName);
           for (const auto& [field, unused] : v.items()) {
             (void)unused;
             if (field != "action" && field != "relation" && field != "action_by_relation")
               fail(origin, s, "'" + raw + "' has an unknown field '" + field + "'");
           }
           verbs_[key(raw, origin, s)] = e;
         }
       }},
      {"compound_actions",
       [&](const json& j, const std::string& s) {
         std::map<std::string, std::string> m;
         readMap(j, m, origin, s, Form::kName, Form::kName);
         for (const auto& [k, v] : m) {
           (void)v;
           if (k.find('+') == std::string::npos)
             fail(origin, s, "keys are 'first+then', not '" + k + "'");
         }
         for (auto& kv : m) compound_actions_[kv.first] = kv.second;
       }},
      {"manner", map(manner_, Form::kPhrase, Form::kName)},
      {"verbless_actions", map(verbless_actions_, Form::kName, Form::kName)},
      {"effector_goal",
       [&](const json& j, const std::string& s) {
         if (!j.is_object())
           fail(origin, s, "must be an object {action, relation, from_relations}");
         if (j.contains("action"))
           effector_goal_.action = stringValue(j["action"], origin, s, "action");
         if (j.contains("relation"))
           effector_goal_.relation = stringValue(j["relation"], origin, s, "relation");
         if (j.contains("from_relations")) {
           if (!j["from_relations"].is_array()) fail(origin, s, "from_relations must be a list");
           for (const auto& r : j["from_relations"])
             effector_goal_.from_relations.insert(
                 stringValue(r, origin, s, "each from_relations entry"));
         }
       }},
      {"relations", map(relations_, Form::kPhrase, Form::kName)},
      {"relation_reference_counts",
       [&](const json& j, const std::string& s) {
         if (!j.is_object()) fail(origin, s, "must be an object (relation -> count)");
         for (const auto& [rel, v] : j.items()) {
           if (!v.is_number_integer() || v.get<int>() < 1 || v.get<int>() > 2)
             fail(origin, s, "the count of '" + rel + "' must be 1 or 2");
           relation_reference_counts_[rel] = v.get<int>();
         }
       }},
      {"sources", list(sources_)},
      {"instruments", list(instruments_)},
      {"nouns", list(nouns_)},
      {"synonyms", map(synonyms_, Form::kPhrase, Form::kPhrase)},
      {"part_nouns", list(part_nouns_)},
      {"effectors", list(effectors_)},
      {"irregular_plurals", map(irregular_plurals_, Form::kPhrase, Form::kPhrase)},
      {"plural_suffix_rules",
       [&](const json& j, const std::string& s) {
         // Replaces the list: rule order matters, and appended rules would come after the
         // catch-all "s" rule and never apply.
         if (!j.is_array()) fail(origin, s, "must be a list of [suffix, replacement]");
         std::vector<std::pair<std::string, std::string>> rules;
         for (const auto& r : j) {
           if (!r.is_array() || r.size() != 2 || !r[0].is_string() || !r[1].is_string() ||
               r[0].get<std::string>().empty())
             fail(origin, s, "each rule must be [\"suffix\", \"replacement\"]");
           rules.emplace_back(r[0].get<std::string>(), r[1].get<std::string>());
         }
         plural_suffix_rules_ = rules;
       }},
      {"singular_endings",
       [&](const json& j, const std::string& s) {
         std::set<std::string> endings;
         readList(j, endings, origin, s);
         for (const auto& e : endings) singular_endings_.push_back(e);
       }},
      {"singular_words", list(singular_words_)},
      {"colors", map(colors_, Form::kPhrase, Form::kPhrase)},
      {"sizes", map(sizes_, Form::kPhrase, Form::kPhrase)},
      {"materials", map(materials_, Form::kPhrase, Form::kPhrase)},
      {"positions", map(positions_, Form::kPhrase, Form::kPhrase)},
      {"modifiers", list(modifiers_)},
      {"filler", list(filler_)},
      {"determiners", list(determiners_)},
      {"pronouns", list(pronouns_)},
      {"conjunctions", list(conjunctions_)},
      {"connectors", list(connectors_)},
      {"particles", list(particles_)},
      {"units", list(units_)},
      {"coordinators", list(coordinators_)},
  };
  for (const auto& [section, value] : doc.items()) {
    const auto r = readers.find(section);
    if (r == readers.end()) {
      std::string known;
      for (const auto& kv : readers) known += (known.empty() ? "" : ", ") + kv.first;
      fail(origin, section, "unknown section (known: " + known + ")");
    }
    r->second(value, section);
  }
  rebuildIndex();
}

void Lexicon::rebuildIndex() {
  index_.clear();
  max_phrase_tokens_ = 1;
  auto add = [this](const std::string& phrase, uint32_t cls) {
    index_[phrase] |= cls;
    size_t words = 1;
    for (char c : phrase) words += c == ' ';
    if (words > max_phrase_tokens_) max_phrase_tokens_ = words;
  };
  for (const auto& s : filler_) add(s, kFiller);
  for (const auto& kv : manner_) add(kv.first, kManner);
  for (const auto& kv : verbs_) add(kv.first, kVerb);
  for (const auto& kv : relations_) add(kv.first, kRelation);
  for (const auto& s : sources_) add(s, kSource);
  for (const auto& s : instruments_) add(s, kInstrument);
  for (const auto& s : conjunctions_) add(s, kConjunction);
  for (const auto& s : connectors_) add(s, kConnector);
  for (const auto& s : pronouns_) add(s, kPronoun);
  for (const auto& s : particles_) add(s, kParticle);
  for (const auto& s : units_) add(s, kUnit);
  for (const auto& s : determiners_) add(s, kDeterminer);
  for (const auto& kv : colors_) add(kv.first, kColor);
  for (const auto& kv : sizes_) add(kv.first, kSize);
  for (const auto& kv : materials_) add(kv.first, kMaterial);
  for (const auto& kv : positions_) add(kv.first, kPosition);
  for (const auto& s : modifiers_) add(s, kModifier);
  for (const auto& s : nouns_) add(s, kNoun);
  for (const auto& kv : synonyms_) {
    add(kv.first, kNoun);
    add(kv.second, kNoun);
  }
  for (const auto& s : part_nouns_) add(s, kPartNoun);
  for (const auto& s : effectors_) add(s, kEffector);
}

std::string Lexicon::find(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}

uint32_t Lexicon::classesOf(const std::string& phrase) const {
  uint32_t cls = 0;
  const auto it = index_.find(phrase);
  if (it != index_.end()) cls = it->second;
  if (cls & kNounClasses) return cls;
  // A plural noun phrase ("coffee mugs") has the noun classes of its singular.
  const size_t space = phrase.rfind(' ');
  const std::string last = space == std::string::npos ? phrase : phrase.substr(space + 1);
  const auto [singular_word, plural] = singular(last);
  if (!plural) return cls;
  const std::string singular_phrase =
      space == std::string::npos ? singular_word : phrase.substr(0, space + 1) + singular_word;
  const auto s = index_.find(singular_phrase);
  if (s != index_.end()) cls |= s->second & kNounClasses;
  return cls;
}

const VerbEntry* Lexicon::verb(const std::string& phrase) const {
  const auto it = verbs_.find(phrase);
  return it == verbs_.end() ? nullptr : &it->second;
}

std::pair<std::string, bool> Lexicon::singular(const std::string& word) const {
  const auto irregular = irregular_plurals_.find(word);
  if (irregular != irregular_plurals_.end()) return {irregular->second, true};
  if (singular_words_.count(word) || isKnownNoun(word)) return {word, false};
  for (const auto& ending : singular_endings_)
    if (endsWith(word, ending)) return {word, false};
  std::string first;
  for (const auto& [suffix, replacement] : plural_suffix_rules_) {
    if (word.size() <= suffix.size() + 1 || !endsWith(word, suffix)) continue;
    const std::string candidate = word.substr(0, word.size() - suffix.size()) + replacement;
    if (isKnownNoun(candidate)) return {candidate, true};
    if (first.empty()) first = candidate;
  }
  if (!first.empty()) return {first, true};
  return {word, false};
}

std::string Lexicon::canonicalNoun(const std::string& singular_phrase) const {
  const auto it = synonyms_.find(singular_phrase);
  return it == synonyms_.end() ? singular_phrase : it->second;
}

bool Lexicon::isKnownNoun(const std::string& singular_phrase) const {
  const auto it = index_.find(singular_phrase);
  return it != index_.end() && (it->second & kNounClasses);
}

bool Lexicon::isPartNoun(const std::string& phrase) const {
  return part_nouns_.count(phrase) > 0 || part_nouns_.count(canonicalNoun(phrase)) > 0;
}

bool Lexicon::isEffector(const std::string& phrase) const {
  return effectors_.count(phrase) > 0 || effectors_.count(canonicalNoun(phrase)) > 0;
}

int Lexicon::referenceCount(const std::string& canonical_relation) const {
  const auto it = relation_reference_counts_.find(canonical_relation);
  return it == relation_reference_counts_.end() ? 1 : it->second;
}

std::string Lexicon::compoundAction(const std::string& first, const std::string& then) const {
  return find(compound_actions_, first + "+" + then);
}

std::string Lexicon::verblessAction(const std::string& canonical_relation) const {
  const std::string a = find(verbless_actions_, canonical_relation);
  return a.empty() ? find(verbless_actions_, "*") : a;
}

}  // namespace contrast
}  // namespace ftncfm
