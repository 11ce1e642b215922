// The parser's vocabulary, loaded from JSON data files (data/*.json), never from code tables, so a
// user adds synonyms, verbs, colors or relations by editing or adding a file.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ftncfm {
namespace contrast {

// A malformed or missing lexicon file; the message names the file and the section.
class LexiconError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a phrase can be; a phrase may be several at once ("orange": a color and a noun).
enum WordClass : uint32_t {
  kFiller = 1u << 0,
  kManner = 1u << 1,
  kVerb = 1u << 2,
  kRelation = 1u << 3,
  kSource = 1u << 4,
  kInstrument = 1u << 5,
  kConjunction = 1u << 6,
  kConnector = 1u << 7,
  kPronoun = 1u << 8,
  kParticle = 1u << 9,
  kDeterminer = 1u << 10,
  kColor = 1u << 11,
  kSize = 1u << 12,
  kMaterial = 1u << 13,
  kPosition = 1u << 14,
  kModifier = 1u << 15,
  kNoun = 1u << 16,  // a listed noun or synonym
  kPartNoun = 1u << 17,
  kEffector = 1u << 18,
  kUnit = 1u << 19,  // "cm": with a number before it, a distance the parser skips
};
// Classes that structure the instruction, against those that make up a noun phrase.
constexpr uint32_t kClauseClasses = kFiller | kManner | kVerb | kRelation | kSource | kInstrument |
                                    kConjunction | kConnector | kPronoun | kParticle;
constexpr uint32_t kAttributeClasses = kColor | kSize | kMaterial | kPosition | kModifier;
constexpr uint32_t kNounClasses = kNoun | kPartNoun | kEffector;
constexpr uint32_t kNounPhraseClasses = kDeterminer | kAttributeClasses | kNounClasses;

struct VerbEntry {
  std::string action;                                     // canonical, e.g. "pick_place"
  std::string relation;                                   // implied when none is named ("touch")
  std::map<std::string, std::string> action_by_relation;  // "in" -> "pick_place" for "move"
};

// "move the gripper to the cube" is an action on the cube, not on the gripper.
struct EffectorGoal {
  std::string action = "reach";
  std::string relation = "touch";
  std::set<std::string> from_relations;
};

class Lexicon {
 public:
  // The data files load() reads from a directory, in this order.
  static const std::vector<std::string>& dataFileNames();

  // Reads every file of dataFileNames() from `dir`; throws LexiconError if one is missing or bad.
  static Lexicon load(const std::string& dir);

  // Adds (and, for mappings, overrides) the sections of one more file, e.g. a user's vocabulary.
  // Any file may hold any section; "about" is documentation and ignored.
  void mergeFile(const std::string& path);
  // The same from JSON text; `origin` names it in error messages.
  void mergeJsonText(const std::string& text, const std::string& origin);

  // Every class of a normalized phrase; noun classes also for a plural ("blocks").
  uint32_t classesOf(const std::string& phrase) const;
  size_t maxPhraseTokens() const { return max_phrase_tokens_; }

  // Canonical value of a phrase in one attribute or relation class; "" if it is not in it.
  std::string color(const std::string& phrase) const { return find(colors_, phrase); }
  std::string size(const std::string& phrase) const { return find(sizes_, phrase); }
  std::string material(const std::string& phrase) const { return find(materials_, phrase); }
  std::string position(const std::string& phrase) const { return find(positions_, phrase); }
  std::string relation(const std::string& phrase) const { return find(relations_, phrase); }
  std::string manner(const std::string& phrase) const { return find(manner_, phrase); }
  const VerbEntry* verb(const std::string& phrase) const;

  // The singular of a noun phrase's last word, and whether it was plural.
  std::pair<std::string, bool> singular(const std::string& word) const;
  // A singular noun phrase's canonical noun: the synonym target, else the phrase itself.
  std::string canonicalNoun(const std::string& singular_phrase) const;
  bool isKnownNoun(const std::string& singular_phrase) const;
  bool isPartNoun(const std::string& canonical_or_surface) const;
  bool isEffector(const std::string& canonical_or_surface) const;
  bool isPronoun(const std::string& phrase) const { return pronouns_.count(phrase) > 0; }
  bool isCoordinator(const std::string& phrase) const { return coordinators_.count(phrase) > 0; }

  int referenceCount(const std::string& canonical_relation) const;  // 1 unless listed
  // "pick" then "pick_place" -> "pick_place"; "" when no rule combines the two.
  std::string compoundAction(const std::string& first, const std::string& then) const;
  // The action of a goal with no verb ("the ball in the bowl"); "" if none applies.
  std::string verblessAction(const std::string& canonical_relation) const;
  const EffectorGoal& effectorGoal() const { return effector_goal_; }

 private:
  static std::string find(const std::map<std::string, std::string>& m, const std::string& key);
  void rebuildIndex();

  std::map<std::string, VerbEntry> verbs_;
  std::map<std::string, std::string> compound_actions_, manner_, verbless_actions_;
  EffectorGoal effector_goal_;
  std::map<std::string, std::string> relations_;
  std::map<std::string, int> relation_reference_counts_;
  std::set<std::string> sources_, instruments_;
  std::set<std::string> nouns_, part_nouns_, effectors_, singular_words_;
  std::map<std::string, std::string> synonyms_, irregular_plurals_;
  std::vector<std::pair<std::string, std::string>> plural_suffix_rules_;
  std::vector<std::string> singular_endings_;
  std::map<std::string, std::string> colors_, sizes_, materials_, positions_;
  std::set<std::string> modifiers_;
  std::set<std::string> filler_, determiners_, pronouns_, conjunctions_, connectors_, particles_,
      units_, coordinators_;

  std::map<std::string, uint32_t> index_;  // phrase -> classes, rebuilt after each merge
  size_t max_phrase_tokens_ = 1;
};

}  // namespace contrast
}  // namespace ftncfm
