# What a speech recogniser writes for the words of a Borg CR10 answer: the number words and
# the scale's own words, misheard. Read by physio_dsl/perception/confusions.py (validated on
# first use); docs/perception.md, "Transcripts and pain", says how the rules use it.
#
# Each form is written from how the word sounds, not from answers: a word that rhymes with
# it or shares its vowel and most of its consonants ("four": for, fore, pour; "six": sex,
# sick; "nine": nein, mine), a word boundary heard in the wrong place ("moderate": mod rate,
# mother rate; "somewhat": some what), or a homophone ("eight": ate; "two": to, too). Write
# a form as the reader sees it: lower case, words separated by one space, contractions
# expanded, no punctuation. A form stands once in the whole file.

# Number words misheard. A form is read as the number only where a rating stands: before a
# scale ("free out of ten"), after a word that asks for a number ("a", "about", "i'd say",
# "maybe", "like a") at the end of its clause ("i'd say a fore"), as the partner of a number
# in a range ("three or for"), or as the whole of a short answer ("hmm tree").
numbers:
  zero: [hero, xero, zeroh]
  one: [won, wan, wun]
  two: [to, too, tu, tue]
  three: [tree, free, thee, threw]
  four: [for, fore, pour, foe, fo]
  five: [fife, hive, fiver, dive, fine]
  six: [sex, sick, sicks, sics, sax, sikhs]
  seven: [heaven, sevin, severn]
  eight: [ate, hate, ait]
  nine: [nein, mine, nigh, nyne]
  ten: [tin, then, den, tan, tenn]

# Forms above that are everyday words ("for me", "i won", "too hard", "in my mind"): read as
# a number only after a word that asks for one ("a for", "say won", "about a to") or alone
# after a hedge ("for, i think"), never after any rating word ("i'd like to" stays words).
everyday: [
  hero, won, wan, to, too, tree, free, thee, threw, for, fore, pour, foe, dive, sex,
  sick, sax, heaven, hate, mine, nigh, tin, den, tan
]

# Forms above that are words of every sentence: read as a number only right after "a" or
# "an" at the end of a clause ("a then") or before a scale ("then out of ten"), so "and
# then", "about then" stay words.
common: [then]

# Forms above that are words of the scale themselves ("fine" is moderate): read as a number
# only before a scale ("a fine out of ten"), so "it was fine", "about a fine" stay words.
before_scale: [fine]

# The scale's own words and their modifiers, misheard, and the words meant. A form is
# replaced only where the word meant fits: after a degree word or a linking verb ("quite
# heart", "it felt moderator", "my arms are a king"), after a body part ("my knee hertz"),
# after a word that asks for a rating ("i'd say modern rate"), inside a phrase of the
# lexicon ("heart work", "peace of cake", "out of breadth"), or as a whole short answer
# ("mother rate"). So "my heart is pounding" keeps its heart and "a week ago" its week.
words:
  # hard, and hard work
  heart: hard
  hart: hard
  hod: hard
  hired: hard
  hot: hard
  harder work: hard work
  # strong
  wrong: strong
  strung: strong
  # light
  lite: light
  like: light
  lied: light
  # weak
  week: weak
  wick: weak
  wheat: weak
  # moderate
  moderator: moderate
  mod rate: moderate
  modern rate: moderate
  mother rate: moderate
  model rate: moderate
  mode rate: moderate
  mod a rate: moderate
  moderate lee: moderately
  moderately: moderate
  # somewhat
  some what: somewhat
  some watt: somewhat
  summit: somewhat
  sum what: somewhat
  # very, extremely, quite
  vary: very
  fairy: very
  ferry: very
  berry: very
  quiet: quite
  extreme lee: extremely
  extreme li: extremely
  # maximal, noticeable, nothing at all
  max mall: maximal
  max a mall: maximal
  maxim all: maximal
  max mum: maximum
  max a mum: maximum
  notice able: noticeable
  notice a bull: noticeable
  nothing a tall: nothing at all
  nothing at tall: nothing at all
  knot thing: nothing
  nut thing: nothing
  # tired, exhausted, shattered
  exhaust it: exhausted
  exhaust ed: exhausted
  tyred: tired
  tied: tired
  tiering: tiring
  tyring: tiring
  tie ring: tiring
  shatter it: shattered
  shatter ed: shattered
  # pain words
  saw: sore
  soar: sore
  a king: aching
  a key: achy
  hertz: hurts
  pane: pain
  # everyday words of the answer
  find: fine
  o k: okay
  oh kay: okay
  challenge in: challenging
  breadth: breath
  peace of cake: piece of cake
  warn out: worn out
  wipe out: wiped out
  cream cracked: cream crackered
  easy pizza: easy peasy
  ease e: easy
  knacker: knackered
  knacked: knackered
  nackered: knackered
  knacker it: knackered

# Forms above that are everyday words ("i like it", "what went wrong", "i was hired"; and
# "moderately", which says how much of the next word, "moderately hard"): read
# as the word meant only at the end of its clause, after a degree word, a linking verb or a
# word that asks for a rating ("very like", "pretty wrong", "it felt like"), or as a whole
# short answer. (A degree word misheard, "fairy hard", is read only before a cue.)
everyday_words: [like, wrong, hired, lied, hot, moderately]
