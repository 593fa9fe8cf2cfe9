"""Words and phrases patients use about exertion, each with a Borg CR10 value and a kind.

Values follow the CR10 anchors: nothing at all 0, very very light 0.5, very light 1,
light 2, moderate 3, somewhat hard 4, hard 5, very hard 7, maximal 10. A bare word has its
plain value ("hard" 5); modifiers ("very", "a bit") and negation move it (see
:mod:`physio_dsl.perception.offline`). Phrases are written as the tokenizer sees them:
contractions expanded ("can't" -> "can not"), lower case.

Kinds: ``effort`` (how hard the exercise was, or whether more could be done), ``pain``,
``fatigue``, ``need`` (a rest, a drink, to stop) and ``neutral`` (fine, okay). Two high
cues of different kinds add up: "still painful and I could do with a drink" is worse than
either alone.

The module is long because it is a vocabulary (a few hundred phrases), not logic.
"""

from __future__ import annotations

__all__ = [
    "ATTENUATORS",
    "BODY_PARTS",
    "COMPARATIVE_AFTER",
    "CUES",
    "EXERCISE_WORDS",
    "EXERTION_VERBS",
    "FATIGUE_WEAK",
    "HEDGES",
    "INTENSIFIERS",
    "MAX_PHRASE",
    "MILD_NEGATION",
    "NEGATORS",
    "OFF_TOPIC_WORDS",
]


def _many(words: str, value: float, kind: str) -> dict[str, tuple[float, str]]:
    return {w.strip(): (value, kind) for w in words.split("|")}


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


CUES: dict[str, tuple[float, str]] = {
    # --- CR10 anchors and the extremes
    **_many(
        "nothing at all|no effort|no effort at all|no exertion|no exertion at all", 0.0, "effort"
    ),
    **_many(
        "did not feel anything|did not feel a thing|barely noticed|hardly noticed|"
        "barely felt|hardly felt|nothing",
        0.5,
        "effort",
    ),
    **_many(
        "maximal|maximum|max|the hardest|hardest|as hard as it gets|the worst|worst", 10.0, "effort"
    ),
    # --- light side
    **_many(
        "effortless|piece of cake|doddle|a doddle|walk in the park|child s play|"
        "could keep going|could go on forever|could keep going for ages|"
        "loads more|lots more|many more",
        1.0,
        "effort",
    ),
    **_many(
        "easy|easier|light|lighter|comfortable|easy going|gentle|lovely|"
        "could do more|could have done more|could do a few more|could do some more|"
        "could have done a few more|could manage more|could be harder|"
        "could have been harder|not enough",
        2.0,
        "effort",
    ),
    # --- neutral
    **_many(
        "fine|okay|ok|alright|all right|good|great|not bad|manageable|so so|moderate|"
        "no problem|no problems|decent|average|normal|steady|medium|reasonable|"
        "comfortable enough|just right|about right",
        3.0,
        "neutral",
    ),
    # --- hard side
    **_many("challenging|uncomfortable|stiff|effortful", 4.0, "effort"),
    **_many(
        "hard|harder|difficult|tough|tougher|heavy|heavier|hard work|hard going|"
        "heavy going|tough going|strenuous|demanding|a lot|a struggle|struggle|"
        "a workout|bad|burning|burns|intense",
        5.0,
        "effort",
    ),
    **_many(
        "struggling|struggled|awful|terrible|horrible|punishing|gruelling|grueling", 6.0, "effort"
    ),
    **_many("too much|too many", 7.0, "effort"),
    **_many(
        "a killer|killer|could not do any more|can not do any more|could not do more|"
        "can not do more|had to stop|could not finish|can not go on|could not go on|"
        "could not carry on|can not carry on",
        8.0,
        "effort",
    ),
    **_many(
        "brutal|unbearable|impossible|could not do another|can not do another|"
        "could not do one more|can not do one more",
        9.0,
        "effort",
    ),
    # --- pain
    **_many(
        "twinge|twinged|twinges|twinging|pulled|pulling|tender|sore|aching|ache|aches", 5.0, "pain"
    ),
    **_many("painful|pain|hurt|hurts|hurting|hurted|sharp pain|stinging", 6.0, "pain"),
    **_many("agony|agonising|agonizing|excruciating", 9.0, "pain"),
    # --- fatigue
    **_many(
        "tired|tiring|weak|weary|shaking|shaky|sweating|sweaty|puffed|tiresome|fatigued",
        5.0,
        "fatigue",
    ),
    **_many("out of breath|breathless|worn|drained|wobbly", 6.0, "fatigue"),
    **_many(
        "exhausted|exhausting|knackered|shattered|worn out|wiped out|done for|dead tired|beat",
        7.0,
        "fatigue",
    ),
    # --- needs
    **_many(
        "need a drink|could do with a drink|need some water|drink of water|"
        "need water|give me a minute|give me a moment|need a minute|need a moment|"
        "catch my breath",
        5.0,
        "need",
    ),
    **_many(
        "need a rest|need a break|have a break|have a rest|take a break|take a rest|"
        "could do with a rest|could do with a break|need to rest|stop for a bit",
        6.0,
        "need",
    ),
    **_many("need to stop|want to stop|can we stop|could we stop|stop now", 7.0, "need"),
    # --- Borg CR10's own words: "weak" is the scale's "light" (2), "strong" its "hard" (5);
    # "extremely strong" is the top anchor. "weak" about the patient is fatigue (see
    # ``FATIGUE_WEAK``).
    **_many("weak|weak effort|a weak effort", 2.0, "effort"),
    **_many(
        "just noticeable|barely noticeable|hardly noticeable|just about noticeable", 0.5, "effort"
    ),
    **_many(
        "hardly registered|barely registered|did not register|not register|nothing whatsoever|"
        "nothing at all really|zero effort|no effort whatsoever|did not feel it",
        0.25,
        "effort",
    ),
    **_many("strong|a strong effort", 5.0, "effort"),
    **_many(
        "extremely strong|maximal effort|maximum effort|max effort|all out|flat out|"
        "everything i had|everything i have got|every ounce|absolute limit|my limit",
        10.0,
        "effort",
    ),
    # --- light side: idioms of ease (British and American)
    **_many(
        "piece of piss|easiest|the easiest|easy as pie|a cinch|cinch|cushy|a breeze|breeze|breezy|"
        "a cakewalk|cakewalk|"
        "a stroll|stroll in the park|could do this all day|could do that all day|"
        "could do it all day|all day long|nothing to it|kids stuff|kid s stuff|"
        "a snap|barely broke a sweat|did not break a sweat|hardly broke a sweat|"
        "no effort to speak of|hardly any effort|barely any effort|did not take much|"
        "took no effort|a doss|plain sailing|easy peasy|simples|too simple",
        1.0,
        "effort",
    ),
    **_many(
        "no sweat|no bother|no biggie|no big deal|no trouble|chill|chilled|simple|"
        "nice and easy|easy enough|easyish|light work|not much effort|not much|"
        "nothing i could not handle|nothing i can not handle|could go again|"
        "could do it again|could manage a few more|plenty left|plenty more in me|"
        "plenty in the tank|relaxed|relaxing|undemanding|painless|better",
        2.0,
        "effort",
    ),
    # --- neutral: middling answers and "same as last time"
    **_many(
        "middling|fair to middling|middle of the road|in between|in the middle|so and so|"
        "nothing special|can not complain|mustn t complain|not too shabby|not shabby|"
        "could be worse|same as last time|same as before|same as usual|about the same|"
        "the same|much the same|no different|not much different|as usual|ordinary|"
        "not too strenuous|fair|fairish|tolerable|bearable|doable|"
        "do able|sort of ok|workable",
        3.0,
        "neutral",
    ),
    # --- hard side: idioms of effort
    **_many(
        "a bit of effort|some effort|an effort|got me working|got me going|"
        "got the heart going|got my heart going|heart going|heart pumping|heart racing|"
        "got the blood pumping|working hard|made me work|made me think|taxing|a stretch|"
        "tricky|awkward|a challenge|a push|pushing it|pushed me",
        4.0,
        "effort",
    ),
    **_many(
        "a slog|slog|a grind|grind|hard graft|graft|a sweat|no picnic|no joke|not a joke|"
        "feeling the burn|feel the burn|felt the burn|the burn|a battle|uphill|"
        "an uphill battle|uphill struggle|heavy lifting|took some doing|takes some doing|"
        "worse|harder work|a lot of effort|lots of effort|"
        "sweating a bit|broke a sweat|working up a sweat|labouring|laboring",
        5.0,
        "effort",
    ),
    **_many(
        "a real slog|a proper slog|a right slog|huffing and puffing|huffing|panting|"
        "gasping|breathing hard|breathing heavily|heavy breathing|blowing|puffing|"
        "a real struggle|a proper struggle|pushing my limits|at my limit|a real battle",
        6.0,
        "effort",
    ),
    **_many(
        "could not have done another|could not have done one more|"
        "could not have done any more|could not have done a single one more|"
        "could not do a single one more|could not do a single more|not a single one more|"
        "not one more|could not manage another|could not manage one more|"
        "could not manage any more|can not manage another|can not manage any more|"
        "one more and i would have|one more would have killed me|nearly finished me|"
        "nearly finished me off|almost finished me off|finished me off|nearly killed me|"
        "almost killed me|killed me|a beast|savage|beastly|murderous|horrendous|"
        "hit the wall|hitting the wall|nearly died|almost died|thought i would die",
        9.0,
        "effort",
    ),
    # --- pain and body-part complaints: verbs of pain
    **_many(
        "niggle|niggling|niggles|a niggle|twingy|achy|achey|tight|tightness|"
        "pinch|pinching|pinched|a pinch|strain|strained|straining|a strain|discomfort|"
        "complaining|protesting|grumbling|dull ache|a dull ache|"
        "a bit of pain|cramp|cramping|crampy|pins and needles|tingling|tingly",
        4.0,
        "pain",
    ),
    **_many(
        "smarting|smarts|throbbing|throbs|throb|pounding|burning up|stinging|"
        "aching all over|it stings|stings|tweaked|jarred|twisted|clicking|grinding|"
        "hurting a bit",
        5.0,
        "pain",
    ),
    **_many(
        "on fire|burning like mad|killing|screaming|screams|shooting pain|"
        "shooting|stabbing|stabbing pain|sharp|searing|in pain|a lot of pain|"
        "giving me grief|giving me gyp|giving me jip|playing up|acting up",
        6.0,
        "pain",
    ),
    **_many(
        "killing me|is killing me|are killing me|in bits|crying out|"
        "stabbing feeling|knife|like a knife|unbearable pain",
        7.0,
        "pain",
    ),
    # --- fatigue: idioms (British and American)
    **_many(
        "flagging|fading|running out of steam|out of steam|losing steam|losing puff|"
        "out of puff|puffed out|winded|heavy legs|heavy arms|arms like lead|"
        "arm like lead|jelly|like jelly|gone to jelly|"
        "feeling it|feel it now|felt it|sleepy|drowsy|lethargic|"
        "sluggish|a bit done|whacked|jiggered|fagged",
        6.0,
        "fatigue",
    ),
    **_many(
        "running on empty|on empty|empty|running on fumes|on fumes|took it out of me|"
        "takes it out of me|taken it out of me|taken a lot out of me|took a lot out of me|"
        "dead on my feet|dog tired|bone tired|ready to drop|fit to drop|all in|done in|"
        "spent|pooped|bushed|zonked|wiped|whacked out|tuckered|tuckered out|"
        "cream crackered|cream crackers|pooped out|beat up|beaten|gassed|blown|"
        "washed out|burnt out|burned out|frazzled|kaput|had it|"
        "i am done|i am finished|wrecked|destroyed|ruined|broken|"
        "fried|toast",
        7.0,
        "fatigue",
    ),
    **_many(
        "nothing left|nothing left in the tank|nothing in the tank|tank is empty|"
        "on my last legs|last legs|completely spent|totally spent|running on nothing|"
        "can barely move|can hardly move|could barely move|could hardly move|"
        "can barely lift|can hardly lift|stick a fork in me|done for|out for the count",
        8.0,
        "fatigue",
    ),
    # --- more everyday forms: exclamations, comparatives with "a lot", symptoms
    **_many(
        "phew|whew|oof|oh boy|a bit much|a little much|bit much|rough|rough going", 5.0, "effort"
    ),
    **_many(
        "gnarly|hairy|hard yakka|yakka|a lot harder|a lot tougher|a lot more difficult|"
        "lots harder|a lot heavier",
        6.0,
        "effort",
    ),
    **_many("a lot easier|lots easier|loads easier", 1.5, "effort"),
    **_many("a lot better|lots better|much better|loads better", 2.0, "effort"),
    **_many("knackering|shattering|wiping", 7.0, "fatigue"),
    **_many(
        "ran a marathon|run a marathon|done a marathon|a marathon|done ten rounds|"
        "been hit by a bus|hit by a truck|hit by a bus",
        7.0,
        "effort",
    ),
    **_many(
        "same old|same old same old|peachy|hunky dory|tickety boo|could have been worse|"
        "no complaints|not too shabby",
        3.0,
        "neutral",
    ),
    **_many("stung|stinging a bit|smarted", 5.0, "pain"),
    **_many(
        "like spaghetti|spaghetti|like noodles|noodles|like rubber|rubbery|like lead|"
        "made of lead|lead weights",
        6.0,
        "fatigue",
    ),
    **_many(
        "dizzy|light headed|lightheaded|feel faint|feeling faint|pass out|passing out|"
        "nauseous|queasy|feel sick|feeling sick|see stars|seeing stars",
        7.0,
        "need",
    ),
    # --- and more of the same, from everyday speech on both sides of the Atlantic
    **_many(
        "could do it in my sleep|in my sleep|with my eyes closed|did not even notice|"
        "light as a feather|smooth sailing|easy breezy|no problem at all|no problemo|"
        "baby stuff|just a warm up|like a warm up|a warm up|nothing much|not much to it",
        1.0,
        "effort",
    ),
    **_many(
        "smooth|went smoothly|fine and dandy|very doable|a light workout|hanging in there|"
        "coping|getting on fine|no issues|all good",
        2.5,
        "neutral",
    ),
    **_many(
        "a toughie|a stinker|a nightmare|nightmare|a pig|a bear|a bugger|a swine|a mission|"
        "an ordeal|murder|it was murder|wore me out|wears me out|worked me hard|"
        "a good workout|a proper workout|kicked my butt|kicked my ass|kicked my arse|"
        "through the wringer|put me through it|gave it my all|gave it everything",
        6.0,
        "effort",
    ),
    **_many(
        "sapped|fagged out|creased|goosed|banjaxed|out of gas|ran out of gas|out of juice|"
        "running out of juice|no energy|zero energy|no energy left|could sleep for a week|"
        "ready for bed|need a nap|need a lie down|ready for a lie down|dead beat|"
        "can barely keep my eyes open|pushed to the limit|pushed to my limit",
        7.0,
        "fatigue",
    ),
    **_many(
        "ouch|ow|owch|owie|ooh ouch|twang|twanged|twangs|spasm|spasms|seized up|seizing up|"
        "locked up|gave way|giving way|bruised|nagging|nagging pain|gnawing|kills|it kills",
        5.0,
        "pain",
    ),
    **_many(
        "time out|let me rest|hold on|give me five|break please|can i have some water|"
        "water please|one sec|just a sec",
        5.0,
        "need",
    ),
    # --- further everyday forms
    **_many(
        "straightforward|pretty straightforward|no bother at all|did not bother me|"
        "could have carried on|could carry on|could have gone on|could go on|"
        "carried on for hours|for hours",
        1.5,
        "effort",
    ),
    **_many(
        "barely anything|hardly anything|next to nothing|not a lot|did not feel any effort|"
        "did not feel any|no effort at all really",
        0.5,
        "effort",
    ),
    **_many(
        "nothing to write home about|like last week|like last time|like before|"
        "much like last week|nothing out of the ordinary",
        3.0,
        "neutral",
    ),
    **_many("workout|a faff|faff|felt that|felt that one|i felt that", 5.0, "effort"),
    **_many(
        "collapse|going to collapse|about to collapse|keel over|going to faint|drop dead",
        9.0,
        "need",
    ),
    # --- needs: to sit down, to recover
    **_many(
        "could do with a sit down|need a sit down|need to sit|need to sit down|"
        "have a sit down|sit down|need a breather|could do with a breather|a breather|"
        "need a sec|need a second|give me a sec|give me a second|hang on a minute|"
        "let me catch my breath|get my breath back|getting my breath back",
        6.0,
        "need",
    ),
    # --- regional fatigue idioms: Irish, Scottish, Australian, New Zealand, American
    **_many(
        "bolloxed|bollixed|bollocksed|buggered|rooted|stuffed|cooked|fecked|wrecked|"
        "flattened|wasted|i am dead|am dead|dead now|hanging|i am hanging|jaded|bet|"
        "whupped|whipped|whooped|plumb tuckered|worn to a frazzle|run ragged|"
        "ran ragged|done me in|did me in|knocked me out|knocked it out of me|"
        "knocked the stuffing out of me|knocked me for six|took the wind out of me|"
        "took the wind out of my sails|dying|i am dying|dying here|legs have gone|"
        "legs are gone|my legs went|legs went|dead legs|like a wet rag|like a zombie|"
        "no power|no strength|no power left|no strength left|no gas left|"
        "nothing left to give|zapped|fit for nothing|good for nothing|ready to collapse|"
        "dead on my feet|out on my feet|on my knees|floored|flaked out|conked out",
        7.0,
        "fatigue",
    ),
    **_many(
        "i am done like dinner|nearly did me in|almost did me in|nearly done me in|"
        "done like dinner|"
        "done like a dinner|i am dying here|on my last legs|could not lift a finger|"
        "can not feel my legs|can not feel my arms|could sleep for a year",
        8.0,
        "fatigue",
    ),
    **_many(
        "weary|tiredness|fatigue|heavy eyes|a bit done in|running low|low on energy|"
        "flagging a bit|lagging|limp|floppy|trembling|shaking legs|legs shaking|"
        "legs are shaking|arms are shaking|quivering",
        5.0,
        "fatigue",
    ),
    # --- hard effort: slang and description of the body working
    **_many(
        "hardcore|mental|insane|nuts|crazy|bonkers|wild|full on|a monster|a bitch|"
        "a bastard|a sod|a right sod|a killer one|killers|tough as nails|tough as old boots|"
        "sweating buckets|sweat buckets|sweating like a pig|sweating cobs|dripping|drenched|"
        "soaked|lungs burning|lungs are burning|heart pounding|heart was pounding|"
        "had to dig deep|dug deep|dig deep|gritted my teeth|grit my teeth|"
        "overdid it|overdone it|over did it|pushed it too far|never again|"
        "a real workout|a proper workout|a good workout|"
        "a real sweat|a real grind|a proper grind",
        6.0,
        "effort",
    ),
    **_many(
        "a real effort|made me work for it|push through|pushed through|"
        "had to push through|pushing through|had to push|had to push myself|"
        "had to work for it|had to work at it|worked for it|rather not do that again|"
        "would rather not do that again|would not want to do that again|"
        "struggled a bit|a bit of a struggle|hard yards|no walk in the park|"
        "no cakewalk|no stroll in the park|no picnic|more than i expected|"
        "more than i thought|harder than it looks|harder than it looked|"
        "sweat on|a sweat on|got the sweat going|working up a sweat|"
        "huff and puff|puffing and panting|tough going|hard going|"
        "a bit much|not a walk in the park|a battle",
        5.0,
        "effort",
    ),
    **_many(
        "heart rate up|got my heart rate up|got the heart rate up|pulse up|"
        "pulse going|got my pulse going|warmed me up|warm now|muscles working|"
        "feel my muscles working|felt my muscles working|felt the muscles|"
        "felt it working|could feel it working|a bit of work|some work|a fair bit of effort|"
        "made me sweat a bit|a good stretch|a fair effort|"
        "not without effort|not effortless|kept me honest",
        4.0,
        "effort",
    ),
    # --- light effort: idioms of ease (British, Irish, Australian, American)
    **_many(
        "fresh as a daisy|fresh|raring to go|ready for more|ready to go again|"
        "easy as|too easy|a pushover|pushover|a picnic|like falling off a log|"
        "easy as abc|easy as one two three|a lark|a holiday|light as air|barely had to try|"
        "did not have to try|did not even try|hardly had to try|no effort required|"
        "forever|for ever|all day|could do that forever|could do this forever|"
        "make it harder|make it tougher|could go harder|bring it on|what else you got|"
        "is that it|is that all|barely a workout|not even a workout|not even tired|"
        "did not even feel it|a bit of a doddle|doddle really",
        1.0,
        "effort",
    ),
    **_many(
        "sweet as|basic|nice|pleasant|enjoyable|fun|a nice stretch|not a bother|"
        "no dramas|no drama|no stress|no sweat at all|not a problem|not problem|"
        "no difficult|not difficult|light enough|easy for me|bit easy|fine for me|"
        "sound|grand job|cushty|handy|sorted",
        2.0,
        "effort",
    ),
    # --- middling: regional "fine"
    **_many(
        "grand|meh|grand so|no worries|it was grand|she will be right|she is right|fair enough|"
        "it is what it is|does the job|did the job|all grand|so so|mediocre|passable|"
        "same as|similar to|similar|no harder|no easier|the usual|like usual|"
        "much of a muchness|neither here nor there|not too hard not too easy|"
        "in the middle|somewhere in the middle|middle of the scale|halfway|half way",
        3.0,
        "neutral",
    ),
    # --- pain, body and symptoms
    **_many(
        "stitch|a stitch|got a stitch|paining|pains|bruise|bruised|sprain|sprained|"
        "raw|burning sensation|a burn|sore now|stiffness|stiff now|"
        "creaky|creaking|crunchy|clicky|locking|gave out|giving out|achiness",
        5.0,
        "pain",
    ),
    **_many(
        "numb|numbness|twitchy|twitching|sensitive|tingles|tweaky",
        4.0,
        "pain",
    ),
    **_many(
        "pulled a muscle|pulled something|tore something|torn something|"
        "something went|something popped|popped|really hurts|hurts like hell|"
        "hurts like mad|killing me now|killer pain",
        7.0,
        "pain",
    ),
    # --- Borg's verbal anchors paraphrased
    **_many(
        "top of the scale|the top of the scale|off the scale|off the charts|"
        "as hard as i can|as hard as i could|as hard as i could go|all i had|"
        "all i have got|my absolute max|absolute max|my max|my maximum|flat out|"
        "could not go any harder|could not have gone any harder|100 percent|"
        "a hundred percent|one hundred percent",
        10.0,
        "effort",
    ),
    **_many(
        "near the top|near the top of the scale|close to the top|close to max|"
        "close to maximum|close to my max|near my max|near my limit|near enough maximal|"
        "nearly maxed out|almost maxed out|maxed out|just short of max",
        9.0,
        "effort",
    ),
    **_many(
        "bottom of the scale|the bottom of the scale|barely there|next to no effort|"
        "hardly there|barely registered at all",
        0.5,
        "effort",
    ),
    **_many(
        "never felt a thing|did not feel a thing at all|felt nothing|i felt nothing|"
        "felt like nothing|no effort needed",
        0.5,
        "effort",
    ),
    # --- exclamations of strain
    **_many("argh|aargh|ugh|urgh|oof|ooft|whoa|wow|jeez|geez|blimey|crikey|gosh", 5.0, "effort"),
    **_many("ooh|oooh|ow ow|ouch ouch|yowch|youch|eek", 5.0, "pain"),
    # --- more of the same, probed on everyday wording
    **_many(
        "torture|"
        "torturous|absolute torture|hell|hellish|sheer hell|absolute hell|pure hell|"
        "felt like hell|feel like hell|feels like hell|purgatory|a form of torture",
        8.0,
        "effort",
    ),
    **_many(
        "in flitters|shot|i am shot|totally shot|can not breathe|could not breathe|"
        "legs are dead|arms are dead|legs feel dead|arms feel dead|dead arms|"
        "legs feel dead",
        7.0,
        "fatigue",
    ),
    **_many("a pull|pull|pulling a bit|tugging|a tug", 5.0, "pain"),
    **_many("burner|a burner|a leg burner|a lung buster|lung buster|a real burner", 6.0, "effort"),
    **_many("racing|heart is racing|pounding heart|racing heart|pulse racing", 5.0, "effort"),
    **_many(
        "brilliant|awesome|perfect|excellent|wonderful|fantastic|superb|smashing|ace|"
        "champion|class|magic|spot on|cracking|top notch|lush|mint|belter",
        3.0,
        "neutral",
    ),
    **_many(
        "kicked my backside|kicked my behind|kicked my bum|kicked my rear|kicked my tail|"
        "kicked my butt good|kicked me|kicked the crap out of me|battered me|"
        "had to work hard|worked hard|had to work really hard",
        6.0,
        "effort",
    ),
    **_many(
        "out of me|took everything out of me|took the life out of me|"
        "took the stuffing out of me|knocked the wind out of me|sucked the life out of me",
        7.0,
        "fatigue",
    ),
    **_many(
        "standing on my head|on my head|with one hand tied behind my back|"
        "with my hands tied|blindfolded",
        1.0,
        "effort",
    ),
    **_many("had to work|had to work a bit|had to try", 4.0, "effort"),
    **_many(
        "what i expected|as expected|as i expected|about what i expected|about as expected|"
        "no worse|no better|not any worse|not any harder|not any easier|no different",
        3.0,
        "neutral",
    ),
    **_many("just about maximal|about maximal|pretty much maximal|all but maximal", 9.0, "effort"),
    **_many(
        "the top end|top end|the high end|high end|upper end|the upper end|top of my range",
        9.0,
        "effort",
    ),
    **_many("the lower end|lower end|low end|the low end|bottom end", 1.5, "effort"),
    **_many("clicked|clicks|click|a click|creaked|creaks", 4.0, "pain"),
    **_many("wobble|a wobble|wobbling|a bit of a wobble|unsteady|off balance", 5.0, "fatigue"),
    **_many(
        "need to lie down|need a lie down|have to lie down|must lie down|wabbit|puggled|"
        "fair puggled|forfochen|knackert|shagged|shagged out|hanging out of my hole",
        7.0,
        "fatigue",
    ),
    **_many(
        "no probs|no prob|nae bother|nae problem|no bovver|nailed it|smashed it|killed it|"
        "aced it|crushed it|owned it|breezed it|breezed through it|sailed through it|"
        "sailed through",
        2.0,
        "effort",
    ),
    **_many(
        "hated it|hated that|hated every second|hated every minute|hated every bit",
        6.0,
        "effort",
    ),
    **_many("loved it|loved that|enjoyed it|enjoyed that|liked it|liked that", 3.0, "neutral"),
    **_many(
        "feel that tomorrow|feel it tomorrow|feel that in the morning|feel it in the morning|"
        "will be sore tomorrow|be stiff tomorrow",
        5.0,
        "fatigue",
    ),
    # --- words of dislike said of an exercise, and what it did to the patient
    **_many(
        "dreadful|grim|nasty|horrid|rotten|miserable|wretched|vile|ghastly|shocking|dire|"
        "atrocious|unpleasant|hideous|evil|sadistic|cruel|a horror|horror show|a nasty one|"
        "overwhelming|overpowering|exhaust|very exhaust",
        6.0,
        "effort",
    ),
    **_many(
        "tested me|stretched me|worked me|that worked me|made me sweat|make me sweat|"
        "got me sweating|challenged me|taxed me|am tire|i am tire",
        5.0,
        "effort",
    ),
    **_many(
        "mild|soft|tame|a bit soft|not much of a challenge|not much of a workout|"
        "not a lot of effort|little effort|minimal effort|low effort",
        2.0,
        "effort",
    ),
    **_many(
        "leisurely|restful|trivial|no challenge|no challenge at all|kid stuff|"
        "child s play|a walkover|walkover|a stroll|a gentle stroll",
        1.0,
        "effort",
    ),
    **_many(
        "groggy|woozy|listless|enervated|worn down|run down|overtired|beaten up",
        6.0,
        "fatigue",
    ),
    **_many(
        "nips|nipping|pinging|zinging|stiffening|stiffening up|tightening|tightening up",
        4.0,
        "pain",
    ),
    **_many("jolt|a jolt|jarring|shooting up|a shooting pain", 5.0, "pain"),
    **_many("getting to me|got to me", 5.0, "fatigue"),
    **_many("sting|a sting|a bit of a sting", 5.0, "pain"),
    **_many("half my max|half of my max|half my maximum|half effort|half of max", 5.0, "effort"),
    # --- capacity: whether it was only just managed, or more was left
    **_many(
        "barely managed|barely managed it|only just managed|only just made it|only just|"
        "barely made it|barely got through|barely got through it|barely finished|"
        "could not have done much more|could not do much more|can not do much more|"
        "could not do many more|can not do many more|not much more in me|"
        "not much left in me|not much left in the tank|my body is done|my body said no|"
        "my body says no|body is done|in a bad way",
        8.0,
        "effort",
    ),
    **_many(
        "just about managed|just about managed it|just about made it|just about got through|"
        "just managed|just made it|managed just|enough for me|that is enough|had enough|"
        "i have had enough|enough now|that was enough|"
        "no more please|please no more|no more for me|no more of that",
        7.0,
        "need",
    ),
    **_many(
        "had to fight|had to fight for|fought for|had to force|forced out|forcing it|"
        "had to really push|had to drag myself",
        6.0,
        "effort",
    ),
    **_many("made it through|got through it|got through|survived|i survived", 5.0, "effort"),
    **_many("that is me finished|me finished|that is me done|me done", 7.0, "fatigue"),
    **_many(
        "could have kept going|could keep going a while|could go longer|could have gone longer|"
        "could have done twice as many|twice as many|got more in me|more in me|"
        "have got more in me|more in the tank|good for another|good for another set|"
        "up for another|ready for another|ready for another one|could do another|"
        "could do another set|happy to do more",
        1.5,
        "effort",
    ),
    **_many(
        "oh my god|omg|oh dear|oh my|goodness me|good lord|lord|christ|christ almighty|"
        "jesus|bloody hell|yikes|holy cow|good grief|goodness|oh boy|oh man|man alive|"
        "mother of god|sweet jesus|heavens|my word|golly",
        5.0,
        "effort",
    ),
    # --- a further round of regional forms (tired / easy / hard / sore)
    **_many(
        "bone weary|blowing a gale|done up|wrung out|ready for my bed|cactus|i am cactus|"
        "smoked|i am smoked|in a heap|in pieces|i am killed|killed|kilt|i am kilt|"
        "blown out|all done|knackered out|tired out|worn to the bone|out of it|"
        "i am flat|feeling flat",
        7.0,
        "fatigue",
    ),
    **_many("tapped out|tapped|hit a wall|gassed out", 8.0, "fatigue"),
    **_many(
        "petered out|sucking wind|dragging|dragging myself|running out of puff", 6.0, "fatigue"
    ),
    **_many(
        "money for old rope|candy from a baby|a no brainer|no brainer|a bludge|bludge|cruisy|"
        "cruising|cruised it|cruised|a gimme|gimme|a slam dunk|slam dunk|easy street|a lay up",
        1.0,
        "effort",
    ),
    **_many("she is apples|she will be apples|more or less ok|more or less fine", 3.0, "neutral"),
    **_many(
        "a mare|a ball breaker|ball breaker|a ballbuster|ballbuster|ball busting|a doozy|"
        "a tall order|tall order|not for the faint hearted|a real test|a proper test",
        6.0,
        "effort",
    ),
    **_many("crook", 5.0, "pain"),
    **_many(
        "more than moderate|above moderate|bit more than moderate|a bit more than moderate|"
        "over moderate|a little more than moderate|just over moderate|harder than moderate|"
        "moderate to hard|moderate plus",
        4.0,
        "effort",
    ),
    **_many("less than moderate|below moderate|under moderate|easier than moderate", 2.0, "effort"),
    **_many(
        "so done|am so done|i am so done|done now|i am done now",
        7.0,
        "fatigue",
    ),
    **_many(
        "need a proper rest|need a good rest|need a long rest|need a real rest|"
        "need a proper break|need a good sit down|need a proper sit down",
        7.0,
        "need",
    ),
    **_many("gammy|dodgy", 4.0, "pain"),
    **_many("sweat|i am sweat|very sweat", 5.0, "effort"),
}

# Words that carry no exertion although they contain a cue: "hard to say" is a hedge.
HEDGES = frozenset(
    {
        "hard to say",
        "hard to tell",
        "difficult to say",
        "difficult to tell",
        "tough to say",
        "tough call",
        "hard to know",
        "do not know",
        "not sure",
        "good question",
        "fair play",
        "not much more",
        "nothing more than that",
        "no more than that",
        "tired of",
        "sick of",
        "sick and tired of",
        "fed up",
        "easy come",
        "easy go",
        "as hell",
        "how many more",
        "how much more",
        "how many left",
        "thank you",
        "thanks",
        "nothing more",
        "nothing else",
        "nothing more to say",
        "not going to lie",
        "to be honest",
        "no idea",
        "hard to explain",
        "difficult to explain",
        "hard to describe",
        "easy to say",
    }
)
# With one of these in the clause, "weak" is about the patient (fatigue 5), not the CR10
# anchor "weak" (2): "I feel weak", "my arm is weak".
FATIGUE_WEAK = frozenset(
    {
        "feel",
        "feels",
        "felt",
        "feeling",
        "am",
        "arm",
        "arms",
        "legs",
        "leg",
        "gone",
        "go",
        "went",
        "shoulder",
        "hand",
        "hands",
        "knees",
        "getting",
        "me",
    }
)

MAX_PHRASE = max(len(p.split()) for p in (*CUES, *HEDGES))

# Body parts: a complaint about one is a pain cue ("my shoulder is complaining").
BODY_PARTS = _words(
    "arm arms shoulder shoulders elbow elbows wrist wrists hand hands finger fingers neck "
    "back knee knees hip hips leg legs thigh thighs calf calves ankle ankles foot feet "
    "muscle muscles joint joints chest side tummy stomach biceps triceps forearm "
    "forearms shin shins hamstring hamstrings groin spine bum heart lungs quads glutes "
    "core abs"
)
# After a cue, these make it a comparison ("harder than last week", "easier than before"):
# relative to an unknown baseline, so its score is kept away from the extremes.
COMPARATIVE_AFTER = frozenset({"than", "compared", "as"})
# Things that are not the exercise: with only a mild cue, "the weather is lovely" is
# off-topic, not a light effort.
OFF_TOPIC_WORDS = _words(
    "weather sun sunny rain raining outside tonight "
    "lunch dinner breakfast tea coffee biscuit food telly tv television programme show "
    "football game match news wife husband daughter son grandson granddaughter "
    "grandchildren children family friend friends cat dog garden bus taxi car doctor "
    "nurse name screen robot music song radio phone hair dress shoes holiday "
    "traffic film films movie movies exam exams quiz rugby cricket golf tennis team teams "
    "referee season league neighbour neighbours neighbor neighbors chat gossip soup "
    "tomatoes vegetables fruit bread shopping supermarket shop prices bills government "
    "politics election job boss office colleague journey flight parking queue glasses book "
    "novel crossword puzzle sudoku church sermon concert pub party wedding funeral "
    "appointment dentist kids grandkids grandkid sister brother mother mum mom dad father "
    "nephew niece cousin carer baby puppy kitten parrot budgie horse horses race races "
    "referendum series episode soap opera theatre cinema life ageing aging sleep "
    "machine computer tablet device wifi internet battery strike strikes war queen king "
    "council tax taxes price cost minister"
)
# Words that tie an answer to the exercise: with one in the sentence, a cue is about it
# even if the grandson or the weather comes up too.
EXERCISE_WORDS = _words(
    "exercise exercises set sets rep reps repetition repetitions workout session routine "
    "round rounds squat squats lift lifts lifting stretch stretches stretching movement "
    "movements physio training those these weights band bands"
)
# "hard to find", "easy to forget" are not about effort; "hard to lift", "easy to do" are.
EXERTION_VERBS = _words(
    "do doing keep finish lift hold move manage breathe carry go get push bend stand walk "
    "raise complete continue stretch straighten reach climb sit kneel grip squeeze balance "
    "control start begin breath stay"
)

# Steps away from moderate (3): one step is +2 for effort up to "hard", +1 otherwise, and -1
# below moderate (so "very hard" = 7, "very painful" = 7, "very light" = 1).
INTENSIFIERS: dict[str, float] = {
    "very": 1.0,
    "really": 1.0,
    "so": 1.0,
    "too": 1.0,
    "super": 1.0,
    "real": 1.0,
    "properly": 1.0,
    "seriously": 1.0,
    "terribly": 1.0,
    "awfully": 1.0,
    "proper": 1.0,
    "extremely": 2.0,
    "incredibly": 2.0,
    "absolutely": 1.5,
    "totally": 1.5,
    "utterly": 2.0,
    "exceptionally": 2.0,
    "pretty": 0.5,
    "rather": 0.5,
    "bloody": 1.0,
    "dead": 1.0,
    "hella": 1.0,
    "wicked": 1.0,
    "mighty": 1.0,
    "damn": 1.0,
    "darn": 1.0,
    "right": 1.0,
    "much": 1.0,
    "way": 1.0,
    "completely": 1.5,
    "insanely": 2.0,
    "ridiculously": 2.0,
    "massively": 1.5,
    "plumb": 0.0,
    "truly": 1.0,
    "quite": 0.0,
    "fairly": 0.0,
    "relatively": 0.0,
    "crazy": 1.0,
    "mad": 1.0,
    "stupid": 1.0,
    "ridiculous": 1.0,
    "freaking": 1.0,
    "fricking": 1.0,
    "flipping": 1.0,
    "friggin": 1.0,
    "frigging": 1.0,
    "effing": 1.0,
    "fecking": 1.0,
    "bleeding": 1.0,
    "damned": 1.0,
    "majorly": 1.0,
    "unbelievably": 2.0,
    "horribly": 1.0,
    "painfully": 1.0,
    "brutally": 1.5,
    "fierce": 1.0,
    "savagely": 1.5,
    "hugely": 1.5,
    "enormously": 1.5,
    "immensely": 1.5,
    "especially": 1.0,
    "particularly": 1.0,
    "awful": 1.0,
    "sick": 1.0,
    "stupidly": 1.0,
    "crazily": 1.0,
    "madly": 1.0,
    "wickedly": 1.0,
    "loads": 1.0,
    "lots": 1.0,
    "heaps": 1.0,
    "miles": 1.0,
    "tons": 1.0,
    "far": 1.0,
    "pure": 1.0,
    "reet": 1.0,
}
# Words that soften a cue towards moderate: "a bit tired" = 4, "a little difficult" = 4.
ATTENUATORS = frozenset(
    {
        "bit",
        "little",
        "slightly",
        "somewhat",
        "mildly",
        "touch",
        "kind",
        "sort",
        "kinda",
        "sorta",
        "tad",
        "mostly",
        "wee",
        "smidge",
        "fraction",
        "almost",
        "nearly",
        "moderately",
        "reasonably",
        "partly",
        "lowkey",
        "slight",
        "minor",
        "small",
        "marginally",
        "semi",
        "close",
    }
)
NEGATORS = frozenset(
    {"not", "never", "no", "nothing", "without", "neither", "nor", "nowhere", "hardly", "barely"}
)
# "not too bad", "not that hard", "not very difficult": moderate rather than easy.
MILD_NEGATION = frozenset(
    {"too", "that", "very", "so", "overly", "terribly", "really", "the", "all", "particularly"}
)
