#include "ftncfm_contrast/instruction_parser.h"

#include <algorithm>
#include <exception>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "noun_phrase.h"
#include "phrase_chunker.h"

namespace ftncfm {
namespace contrast {

namespace {

constexpr size_t kNone = static_cast<size_t>(-1);

// A chunk after noun phrases are analyzed and parts attached to their owners.
struct Item {
  ChunkKind kind;
  Span span;
  std::string text;
  NounPhrase np;  // for kNounPhrase
};

ParseError error(ParseErrorKind kind, std::string reason) {
  return ParseError{kind, std::move(reason)};
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "the top drawer" of "the cabinet", or the possessive "the cabinet's top drawer": the owner is
// the object and the part words describe where to act on it. Anything else ("a bag of chips")
// stays one compound noun.
NounPhrase attachPart(const NounPhrase& part, const NounPhrase& owner,
                      const std::vector<Token>& tokens, const Lexicon& lexicon) {
  const Span whole{std::min(part.object.span.begin, owner.object.span.begin),
                   std::max(part.object.span.end, owner.object.span.end)};
  if (part.determiners_only && owner.ok) {  // "all of the cubes"
    NounPhrase r = owner;
    r.object.span = whole;
    return r;
  }
  if (!part.ok) return part;
  if (!owner.ok) return owner;
  if (lexicon.isPartNoun(part.object.noun) && !part.object.plural) {
    NounPhrase r = owner;
    r.object.part = joinTokens(tokens, part.content.begin, part.content.end);
    r.object.part_span = part.content;
    r.object.span = whole;
    return r;
  }
  NounPhrase r = part;
  if (part.object.span.begin < owner.object.span.begin) {  // "bag of chips"
    r.object.noun += " of " + joinTokens(tokens, owner.content.begin, owner.content.end);
    r.object.noun_span.end = owner.object.span.end;
  } else {  // "the chef's knife": the owner only describes it
    r.object.modifiers.insert(r.object.modifiers.begin(),
                              joinTokens(tokens, owner.content.begin, owner.content.end));
  }
  r.object.span = whole;
  return r;
}

// "the yellow and white mug": one object with two colors, not two objects.
bool joinColors(const NounPhrase& first, const NounPhrase& second, NounPhrase* joined) {
  const ObjectPhrase a = first.object;  // copies: `joined` may be `first`
  const Span first_content = first.content;
  const ObjectPhrase& b = second.object;
  if (!first.attributes_only || a.color.empty() || !a.size.empty() || !a.material.empty() ||
      !a.position.empty() || !a.modifiers.empty() || !second.ok || b.color.empty() ||
      b.color_span.begin != second.content.begin)
    return false;
  *joined = second;
  joined->object.color = a.color + " and " + b.color;
  joined->object.color_span = Span{a.color_span.begin, b.color_span.end};
  joined->object.span = Span{a.span.begin, b.span.end};
  joined->content = Span{first_content.begin, second.content.end};
  return true;
}

std::vector<Item> buildItems(const std::vector<Chunk>& chunks, const std::vector<Token>& tokens,
                             const Lexicon& lexicon) {
  std::vector<Item> items;
  for (size_t c = 0; c < chunks.size(); ++c) {
    const Chunk& ch = chunks[c];
    if (ch.kind == ChunkKind::kConnector) continue;  // a stray "of"
    Item item{ch.kind, ch.span, ch.text, {}};
    if (ch.kind == ChunkKind::kNounPhrase) {
      item.np = analyzeNounPhrase(tokens, ch.span, lexicon);
      if (c + 2 < chunks.size() && chunks[c + 1].kind == ChunkKind::kConjunction &&
          lexicon.isCoordinator(chunks[c + 1].text) &&
          chunks[c + 2].kind == ChunkKind::kNounPhrase &&
          joinColors(item.np, analyzeNounPhrase(tokens, chunks[c + 2].span, lexicon), &item.np))
        c += 2;
      if (ch.possessive && c + 1 < chunks.size() && chunks[c + 1].kind == ChunkKind::kNounPhrase) {
        item.np = attachPart(analyzeNounPhrase(tokens, chunks[c + 1].span, lexicon), item.np,
                             tokens, lexicon);
        ++c;
      }
      while (c + 2 < chunks.size() && chunks[c + 1].kind == ChunkKind::kConnector &&
             chunks[c + 2].kind == ChunkKind::kNounPhrase) {
        item.np = attachPart(item.np, analyzeNounPhrase(tokens, chunks[c + 2].span, lexicon),
                             tokens, lexicon);
        c += 2;
      }
      item.span = item.np.object.span;
      item.text = joinTokens(tokens, item.span.begin, item.span.end);
    }
    items.push_back(std::move(item));
  }
  return items;
}

struct Relation {
  size_t item = kNone;
  std::string canonical;
  size_t reference = kNone, reference2 = kNone;
};

ParseResult parseTokens(const std::string& instruction, std::vector<Token> tokens,
                        const Lexicon& lexicon) {
  if (tokens.empty()) return error(ParseErrorKind::kEmpty, "empty instruction");
  const std::vector<Item> items = buildItems(chunkInstruction(tokens, lexicon), tokens, lexicon);
  const std::string normalized = joinTokens(tokens, 0, tokens.size());
  auto isNp = [&](size_t k) { return k < items.size() && items[k].kind == ChunkKind::kNounPhrase; };

  std::vector<size_t> verbs;
  std::vector<Relation> relations;
  size_t source = kNone, instrument = kNone, manner = kNone;
  Span manner_span;
  std::vector<size_t> candidates;           // noun phrases that may be the key object
  std::vector<size_t> pronoun_antecedents;  // kNone for a pronoun with nothing before it
  std::vector<std::string> unresolved_pronouns;

  for (size_t k = 0; k < items.size(); ++k) {
    const Item& it = items[k];
    switch (it.kind) {
      case ChunkKind::kVerb:
        verbs.push_back(k);
        break;
      case ChunkKind::kRelation: {
        Relation r;
        r.item = k;
        r.canonical = lexicon.relation(it.text);
        const int needed = lexicon.referenceCount(r.canonical);
        if (k + 1 < items.size() && items[k + 1].kind == ChunkKind::kPronoun)
          return error(ParseErrorKind::kUnresolvedPronoun,
                       "the reference object of " + quoted(it.text) + " is a pronoun (" +
                           quoted(items[k + 1].text) + "); name the object");
        if (!isNp(k + 1))
          return error(ParseErrorKind::kMissingReference,
                       "relation " + quoted(it.text) + " has no reference object");
        if (!items[k + 1].np.ok) return error(ParseErrorKind::kNoObject, items[k + 1].np.reason);
        r.reference = ++k;
        if (needed == 2 && !items[r.reference].np.object.plural) {
          if (!(k + 1 < items.size() && items[k + 1].kind == ChunkKind::kConjunction &&
                lexicon.isCoordinator(items[k + 1].text) && isNp(k + 2)))
            return error(ParseErrorKind::kMissingReference,
                         "relation " + quoted(it.text) +
                             " needs two reference objects, found only " +
                             quoted(items[r.reference].text));
          if (!items[k + 2].np.ok) return error(ParseErrorKind::kNoObject, items[k + 2].np.reason);
          r.reference2 = k + 2;
          k += 2;
        }
        relations.push_back(r);
        break;
      }
      case ChunkKind::kSource:
      case ChunkKind::kInstrument:
        if (isNp(k + 1)) {
          if (!items[k + 1].np.ok) return error(ParseErrorKind::kNoObject, items[k + 1].np.reason);
          (it.kind == ChunkKind::kSource ? source : instrument) = k + 1;
          ++k;
        }
        break;
      case ChunkKind::kManner:
        manner = k;
        manner_span = it.span;
        if (k + 1 < items.size() && items[k + 1].kind == ChunkKind::kPronoun)  // "by pushing it"
          manner_span.end = items[++k].span.end;
        break;
      case ChunkKind::kPronoun: {
        // "pick up the cube and put it ...": the most recent object that is not a reference.
        size_t antecedent = kNone;
        if (!candidates.empty()) antecedent = candidates.back();
        if (antecedent == kNone)
          unresolved_pronouns.push_back(it.text);
        else
          pronoun_antecedents.push_back(antecedent);
        break;
      }
      case ChunkKind::kNounPhrase:
        candidates.push_back(k);
        break;
      case ChunkKind::kConjunction:
      case ChunkKind::kConnector:
        break;
    }
  }

  if (verbs.empty() && relations.empty() && manner == kNone) {
    for (size_t c : candidates)
      if (items[c].np.ok)
        return error(ParseErrorKind::kNoAction,
                     "no action verb or spatial relation in " + quoted(normalized));
    if (!candidates.empty())
      return error(ParseErrorKind::kNoObject, items[candidates.front()].np.reason);
    return error(ParseErrorKind::kNoObject, "no object noun found in " + quoted(normalized));
  }

  // The key object: one distinct object among the candidates and the pronouns' antecedents; the
  // robot's own effector only when nothing else is named ("hey robot, push the cube").
  std::set<size_t> keys(candidates.begin(), candidates.end());
  keys.insert(pronoun_antecedents.begin(), pronoun_antecedents.end());
  bool any_object = false;
  for (size_t k : keys) any_object = any_object || !(items[k].np.ok && items[k].np.object.effector);
  if (any_object)
    for (auto k = keys.begin(); k != keys.end();)
      k = (items[*k].np.ok && items[*k].np.object.effector) ? keys.erase(k) : std::next(k);
  if (keys.size() > 1) {
    std::string names;
    for (size_t k : keys) names += (names.empty() ? "" : ", ") + quoted(items[k].text);
    return error(ParseErrorKind::kMultipleObjects,
                 "several key objects (" + names + "); one key object per instruction");
  }
  if (relations.size() > 1) {
    std::string names;
    for (const auto& r : relations)
      names += (names.empty() ? "" : ", ") + quoted(items[r.item].text);
    return error(ParseErrorKind::kMultipleRelations,
                 "several spatial relations (" + names + "); one per instruction");
  }
  const Relation* relation = relations.empty() ? nullptr : &relations.front();

  // "move the gripper to the cube", "go to the cube": the robot moves itself to an object.
  const EffectorGoal& goal = lexicon.effectorGoal();
  const bool effector_goal = relation && goal.from_relations.count(relation->canonical) &&
                             (keys.empty() || items[*keys.begin()].np.object.effector);
  if (keys.empty() && !effector_goal) {
    if (!unresolved_pronouns.empty())
      return error(ParseErrorKind::kUnresolvedPronoun,
                   quoted(unresolved_pronouns.front()) + " refers to no earlier object");
    if (relation)
      return error(ParseErrorKind::kNoObject,
                   "no key object: " + quoted(items[relation->reference].text) +
                       " is the reference of " + quoted(items[relation->item].text));
    return error(ParseErrorKind::kNoObject, "no object noun found in " + quoted(normalized));
  }
  if (!keys.empty() && !items[*keys.begin()].np.ok)
    return error(ParseErrorKind::kNoObject, items[*keys.begin()].np.reason);

  InstructionParse p;
  p.instruction = instruction;
  if (relation) {
    p.relation = relation->canonical;
    p.relation_span = items[relation->item].span;
  }

  // The action: each verb's own (refined by the relation), combined across clauses.
  std::string action;
  std::string action_verb;
  for (size_t v : verbs) {
    const VerbEntry* entry = lexicon.verb(items[v].text);
    if (!entry) continue;
    p.verb_spans.push_back(items[v].span);
    std::string a = entry->action;
    const auto refined = entry->action_by_relation.find(p.relation);
    if (!p.relation.empty() && refined != entry->action_by_relation.end()) a = refined->second;
    if (p.relation.empty() && !entry->relation.empty()) {
      p.relation = entry->relation;
      p.relation_implied = true;
    }
    if (action.empty() || a == action) {
      action = a;
    } else if (!lexicon.compoundAction(action, a).empty()) {
      action = lexicon.compoundAction(action, a);
    } else {
      return error(ParseErrorKind::kMultipleActions,
                   "several actions (" + quoted(action) + " from " + quoted(action_verb) + ", " +
                       quoted(a) + " from " + quoted(items[v].text) +
                       ") and no compound_actions rule combines them");
    }
    action_verb = items[v].text;
  }
  if (verbs.empty() && relation) action = lexicon.verblessAction(relation->canonical);
  if (manner != kNone) {
    action = lexicon.manner(items[manner].text);
    p.manner_span = manner_span;
  }
  if (effector_goal) {
    action = goal.action;
    p.relation = goal.relation;
    p.relation_implied = true;
    p.key = items[relation->reference].np.object;
  } else {
    p.key = items[*keys.begin()].np.object;
    if (relation) p.reference = items[relation->reference].np.object;
    if (relation && relation->reference2 != kNone)
      p.reference2 = items[relation->reference2].np.object;
  }
  if (action.empty())
    return error(ParseErrorKind::kNoAction,
                 "no action verb or spatial relation in " + quoted(normalized));
  p.action = action;
  if (source != kNone) p.source = items[source].np.object;
  if (instrument != kNone) p.instrument = items[instrument].np.object;
  p.tokens = std::move(tokens);
  return p;
}

}  // namespace

ParseResult InstructionParser::parse(const std::string& instruction) const {
  try {
    if (instruction.size() > kMaxInstructionBytes)
      return error(ParseErrorKind::kTooLong,
                   "instruction of " + std::to_string(instruction.size()) +
                       " bytes; the limit is " + std::to_string(kMaxInstructionBytes));
    return parseTokens(instruction, tokenize(instruction), lexicon_);
  } catch (const std::exception& e) {
    return error(ParseErrorKind::kInternal, std::string("internal parser error: ") + e.what());
  } catch (...) {
    return error(ParseErrorKind::kInternal, "internal parser error");
  }
}

}  // namespace contrast
}  // namespace ftncfm
