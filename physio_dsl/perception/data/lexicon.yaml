# The exertion lexicon: words and phrases patients use about an exercise, each with a Borg
# CR10 value, grouped by kind; and the words that modify them or tie them to the exercise.
# Read by physio_dsl/perception/lexicon.py (validated on first use); docs/perception.md
# describes how the rules use it.
#
# Values follow the CR10 anchors: nothing at all 0, very very light 0.5, very light 1,
# light 2, moderate 3, somewhat hard 4, hard 5, very hard 7, maximal 10. A bare word has its
# plain value ("hard" 5); modifiers ("very", "a bit") and negation move it. Kinds: effort
# (how hard the exercise was, or whether more could be done), neutral (fine, okay), pain,
# fatigue and need (a rest, a drink, to stop). Two high cues of different kinds add up:
# "still painful and I could do with a drink" is worse than either alone.
#
# Write a phrase as the reader sees it: lower case, words separated by one space,
# contractions expanded ("can not", "i am", "child s play"), no punctuation. A phrase stands
# once in the whole file: the loader rejects a phrase listed twice (in one kind or in two)
# and names both lines. Words YAML would read as true/false (no, yes, on, off) need quotes.
#
# Choices made where the old Python table listed a phrase twice with two scores (the later
# one had silently won; the winner is kept, so no reading changed):
# - "stinging" is pain 5, with "stings", "it stings", "stung" and "smarting" (it had also
#   been listed at 6 with "painful" and "hurt"): a sting is sharp but brief, and the labelled
#   "a bit of a sting in my elbow" is 5.
# - "done for" is fatigue 8, with "out for the count" and "nothing left in the tank" (it had
#   also been listed at 7 with "exhausted"): finished, past exhausted (7) but short of the
#   top of the scale.
# - "weak" is effort 2, the CR10 anchor ("weak" is the scale's "light"); said of the
#   patient ("I feel weak", "my arm is weak") it is read as fatigue 5 by the rule that uses
#   fatigue_weak below (it had also been listed as fatigue 5).

cues:
  # how hard the exercise was, or whether more could be done
  effort:
    # CR10 anchors and the extremes
    nothing at all: 0
    no effort: 0
    no effort at all: 0
    no exertion: 0
    no exertion at all: 0
    did not feel anything: 0.5
    did not feel a thing: 0.5
    barely noticed: 0.5
    hardly noticed: 0.5
    barely felt: 0.5
    hardly felt: 0.5
    nothing: 0.5
    maximal: 10
    maximum: 10
    max: 10
    the hardest: 10
    hardest: 10
    as hard as it gets: 10
    the worst: 10
    worst: 10
    # light side
    effortless: 1
    piece of cake: 1
    doddle: 1
    a doddle: 1
    walk in the park: 1
    child s play: 1
    could keep going: 1
    could go on forever: 1
    could keep going for ages: 1
    loads more: 1
    lots more: 1
    many more: 1
    easy: 2
    easier: 2
    light: 2
    lighter: 2
    comfortable: 2
    easy going: 2
    gentle: 2
    lovely: 2
    could do more: 2
    could have done more: 2
    could do a few more: 2
    could do some more: 2
    could have done a few more: 2
    could manage more: 2
    could be harder: 2
    could have been harder: 2
    not enough: 2
    # hard side
    challenging: 4
    uncomfortable: 4
    stiff: 4
    effortful: 4
    hard: 5
    harder: 5
    difficult: 5
    tough: 5
    tougher: 5
    heavy: 5
    heavier: 5
    hard work: 5
    hard going: 5
    heavy going: 5
    tough going: 5
    strenuous: 5
    demanding: 5
    a lot: 5
    a struggle: 5
    struggle: 5
    a workout: 5
    bad: 5
    burning: 5
    burns: 5
    intense: 5
    struggling: 6
    struggled: 6
    awful: 6
    terrible: 6
    horrible: 6
    punishing: 6
    gruelling: 6
    grueling: 6
    too much: 7
    too many: 7
    a killer: 8
    killer: 8
    could not do any more: 8
    can not do any more: 8
    could not do more: 8
    can not do more: 8
    had to stop: 8
    could not finish: 8
    can not go on: 8
    could not go on: 8
    could not carry on: 8
    can not carry on: 8
    brutal: 9
    unbearable: 9
    impossible: 9
    could not do another: 9
    can not do another: 9
    could not do one more: 9
    can not do one more: 9
    # Borg CR10's own words: "weak" is the scale's "light" (2), "strong" its "hard" (5);
    # "extremely strong" is the top anchor. "weak" about the patient is fatigue (see
    # ``FATIGUE_WEAK``).
    weak: 2
    weak effort: 2
    a weak effort: 2
    just noticeable: 0.5
    barely noticeable: 0.5
    hardly noticeable: 0.5
    just about noticeable: 0.5
    hardly registered: 0.25
    barely registered: 0.25
    did not register: 0.25
    not register: 0.25
    nothing whatsoever: 0.25
    nothing at all really: 0.25
    zero effort: 0.25
    no effort whatsoever: 0.25
    did not feel it: 0.25
    strong: 5
    a strong effort: 5
    extremely strong: 10
    maximal effort: 10
    maximum effort: 10
    max effort: 10
    all out: 10
    flat out: 10
    everything i had: 10
    everything i have got: 10
    every ounce: 10
    absolute limit: 10
    my limit: 10
    # light side: idioms of ease (British and American)
    piece of piss: 1
    easiest: 1
    the easiest: 1
    easy as pie: 1
    a cinch: 1
    cinch: 1
    cushy: 1
    a breeze: 1
    breeze: 1
    breezy: 1
    a cakewalk: 1
    cakewalk: 1
    a stroll: 1
    stroll in the park: 1
    could do this all day: 1
    could do that all day: 1
    could do it all day: 1
    all day long: 1
    nothing to it: 1
    kids stuff: 1
    kid s stuff: 1
    a snap: 1
    barely broke a sweat: 1
    did not break a sweat: 1
    hardly broke a sweat: 1
    no effort to speak of: 1
    hardly any effort: 1
    barely any effort: 1
    did not take much: 1
    took no effort: 1
    a doss: 1
    plain sailing: 1
    easy peasy: 1
    simples: 1
    too simple: 1
    no sweat: 2
    no bother: 2
    no biggie: 2
    no big deal: 2
    no trouble: 2
    chill: 2
    chilled: 2
    simple: 2
    nice and easy: 2
    easy enough: 2
    easyish: 2
    light work: 2
    not much effort: 2
    not much: 2
    nothing i could not handle: 2
    nothing i can not handle: 2
    could go again: 2
    could do it again: 2
    could manage a few more: 2
    plenty left: 2
    plenty more in me: 2
    plenty in the tank: 2
    relaxed: 2
    relaxing: 2
    undemanding: 2
    painless: 2
    pain free: 2
    better: 2
    # hard side: idioms of effort
    a bit of effort: 4
    some effort: 4
    an effort: 4
    got me working: 4
    got me going: 4
    got the heart going: 4
    got my heart going: 4
    heart going: 4
    heart pumping: 4
    heart racing: 4
    got the blood pumping: 4
    working hard: 4
    made me work: 4
    made me think: 4
    taxing: 4
    a stretch: 4
    tricky: 4
    awkward: 4
    a challenge: 4
    a push: 4
    pushing it: 4
    pushed me: 4
    a slog: 5
    slog: 5
    a grind: 5
    grind: 5
    hard graft: 5
    graft: 5
    a sweat: 5
    no picnic: 5
    no joke: 5
    not a joke: 5
    feeling the burn: 5
    feel the burn: 5
    felt the burn: 5
    the burn: 5
    a battle: 5
    uphill: 5
    an uphill battle: 5
    uphill struggle: 5
    heavy lifting: 5
    took some doing: 5
    takes some doing: 5
    worse: 5
    harder work: 5
    a lot of effort: 5
    kept me on my toes: 4
    keeps you on your toes: 4
    lots of effort: 5
    sweating a bit: 5
    broke a sweat: 5
    working up a sweat: 5
    labouring: 5
    laboring: 5
    a real slog: 6
    a proper slog: 6
    a right slog: 6
    huffing and puffing: 6
    huffing: 6
    panting: 6
    gasping: 6
    breathing hard: 6
    breathing heavily: 6
    heavy breathing: 6
    blowing: 6
    puffing: 6
    a real struggle: 6
    a proper struggle: 6
    pushing my limits: 6
    at my limit: 6
    a real battle: 6
    could not have done another: 9
    could not have done one more: 9
    could not have done any more: 9
    could not have done a single one more: 9
    could not do a single one more: 9
    could not do a single more: 9
    not a single one more: 9
    not one more: 9
    could not manage another: 9
    could not manage one more: 9
    could not manage any more: 9
    can not manage another: 9
    can not manage any more: 9
    one more and i would have: 9
    one more would have killed me: 9
    nearly finished me: 9
    nearly finished me off: 9
    almost finished me off: 9
    finished me off: 9
    nearly killed me: 9
    almost killed me: 9
    killed me: 9
    a beast: 9
    savage: 9
    beastly: 9
    murderous: 9
    horrendous: 9
    hit the wall: 9
    hitting the wall: 9
    nearly died: 9
    almost died: 9
    thought i would die: 9
    # more everyday forms: exclamations, comparatives with "a lot", symptoms
    phew: 5
    whew: 5
    oof: 5
    oh boy: 5
    a bit much: 5
    a little much: 5
    bit much: 5
    rough: 5
    rough going: 5
    gnarly: 6
    hairy: 6
    hard yakka: 6
    yakka: 6
    a lot harder: 6
    a lot tougher: 6
    a lot more difficult: 6
    lots harder: 6
    a lot heavier: 6
    a lot easier: 1.5
    lots easier: 1.5
    loads easier: 1.5
    a lot better: 2
    lots better: 2
    much better: 2
    loads better: 2
    ran a marathon: 7
    run a marathon: 7
    done a marathon: 7
    a marathon: 7
    done ten rounds: 7
    been hit by a bus: 7
    hit by a truck: 7
    hit by a bus: 7
    # and more of the same, from everyday speech on both sides of the Atlantic
    could do it in my sleep: 1
    in my sleep: 1
    with my eyes closed: 1
    did not even notice: 1
    light as a feather: 1
    smooth sailing: 1
    easy breezy: 1
    no problem at all: 1
    no problemo: 1
    baby stuff: 1
    just a warm up: 1
    like a warm up: 1
    a warm up: 1
    nothing much: 1
    not much to it: 1
    a toughie: 6
    a stinker: 6
    a nightmare: 6
    nightmare: 6
    a pig: 6
    a bear: 6
    a bugger: 6
    a swine: 6
    a mission: 6
    an ordeal: 6
    murder: 6
    it was murder: 6
    wore me out: 6
    wears me out: 6
    worked me hard: 6
    a good workout: 6
    a proper workout: 6
    kicked my butt: 6
    kicked my ass: 6
    kicked my arse: 6
    through the wringer: 6
    put me through it: 6
    gave it my all: 6
    gave it everything: 6
    # further everyday forms
    straightforward: 1.5
    pretty straightforward: 1.5
    no bother at all: 1.5
    did not bother me: 1.5
    could have carried on: 1.5
    could carry on: 1.5
    could have gone on: 1.5
    could go on: 1.5
    carried on for hours: 1.5
    for hours: 1.5
    barely anything: 0.5
    hardly anything: 0.5
    next to nothing: 0.5
    not a lot: 0.5
    did not feel any effort: 0.5
    did not feel any: 0.5
    no effort at all really: 0.5
    workout: 5
    a faff: 5
    faff: 5
    felt that: 5
    felt that one: 5
    i felt that: 5
    # hard effort: slang and description of the body working
    hardcore: 6
    mental: 6
    insane: 6
    nuts: 6
    crazy: 6
    bonkers: 6
    wild: 6
    full on: 6
    a monster: 6
    a bitch: 6
    a bastard: 6
    a sod: 6
    a right sod: 6
    a killer one: 6
    killers: 6
    tough as nails: 6
    tough as old boots: 6
    sweating buckets: 6
    sweat buckets: 6
    sweating like a pig: 6
    sweating cobs: 6
    dripping: 6
    drenched: 6
    soaked: 6
    lungs burning: 6
    lungs are burning: 6
    heart pounding: 6
    heart was pounding: 6
    had to dig deep: 6
    dug deep: 6
    dig deep: 6
    gritted my teeth: 6
    grit my teeth: 6
    overdid it: 6
    overdone it: 6
    over did it: 6
    pushed it too far: 6
    never again: 6
    a real workout: 6
    a real sweat: 6
    a real grind: 6
    a proper grind: 6
    a real effort: 5
    made me work for it: 5
    push through: 5
    pushed through: 5
    had to push through: 5
    pushing through: 5
    had to push: 5
    had to push myself: 5
    had to work for it: 5
    had to work at it: 5
    worked for it: 5
    rather not do that again: 5
    would rather not do that again: 5
    would not want to do that again: 5
    struggled a bit: 5
    a bit of a struggle: 5
    hard yards: 5
    no walk in the park: 5
    no cakewalk: 5
    no stroll in the park: 5
    more than i expected: 5
    more than i thought: 5
    harder than it looks: 5
    harder than it looked: 5
    sweat on: 5
    a sweat on: 5
    got the sweat going: 5
    huff and puff: 5
    puffing and panting: 5
    not a walk in the park: 5
    heart rate up: 4
    got my heart rate up: 4
    got the heart rate up: 4
    pulse up: 4
    pulse going: 4
    got my pulse going: 4
    warmed me up: 4
    warm now: 4
    muscles working: 4
    feel my muscles working: 4
    felt my muscles working: 4
    felt the muscles: 4
    felt it working: 4
    could feel it working: 4
    a bit of work: 4
    some work: 4
    a fair bit of effort: 4
    made me sweat a bit: 4
    a good stretch: 4
    a fair effort: 4
    not without effort: 4
    not effortless: 4
    kept me honest: 4
    # light effort: idioms of ease (British, Irish, Australian, American)
    fresh as a daisy: 1
    fresh: 1
    raring to go: 1
    ready for more: 1
    ready to go again: 1
    easy as: 1
    too easy: 1
    a pushover: 1
    pushover: 1
    a picnic: 1
    like falling off a log: 1
    easy as abc: 1
    easy as one two three: 1
    a lark: 1
    a holiday: 1
    light as air: 1
    barely had to try: 1
    did not have to try: 1
    did not even try: 1
    hardly had to try: 1
    no effort required: 1
    forever: 1
    for ever: 1
    all day: 1
    could do that forever: 1
    could do this forever: 1
    make it harder: 1
    make it tougher: 1
    could go harder: 1
    bring it on: 1
    what else you got: 1
    is that it: 1
    is that all: 1
    barely a workout: 1
    not even a workout: 1
    not even tired: 1
    did not even feel it: 1
    a bit of a doddle: 1
    doddle really: 1
    sweet as: 2
    basic: 2
    nice: 2
    pleasant: 2
    enjoyable: 2
    fun: 2
    a nice stretch: 2
    not a bother: 2
    no dramas: 2
    no drama: 2
    no stress: 2
    no sweat at all: 2
    not a problem: 2
    not problem: 2
    no difficult: 2
    not difficult: 2
    light enough: 2
    easy for me: 2
    bit easy: 2
    fine for me: 2
    sound: 2
    grand job: 2
    cushty: 2
    handy: 2
    sorted: 2
    # Borg's verbal anchors paraphrased
    top of the scale: 10
    the top of the scale: 10
    off the scale: 10
    off the charts: 10
    as hard as i can: 10
    as hard as i could: 10
    as hard as i could go: 10
    all i had: 10
    all i have got: 10
    my absolute max: 10
    absolute max: 10
    my max: 10
    my maximum: 10
    could not go any harder: 10
    could not have gone any harder: 10
    100 percent: 10
    a hundred percent: 10
    one hundred percent: 10
    near the top: 9
    near the top of the scale: 9
    close to the top: 9
    close to max: 9
    close to maximum: 9
    close to my max: 9
    near my max: 9
    near my limit: 9
    near enough maximal: 9
    nearly maxed out: 9
    almost maxed out: 9
    maxed out: 9
    just short of max: 9
    bottom of the scale: 0.5
    the bottom of the scale: 0.5
    barely there: 0.5
    next to no effort: 0.5
    hardly there: 0.5
    barely registered at all: 0.5
    never felt a thing: 0.5
    did not feel a thing at all: 0.5
    felt nothing: 0.5
    i felt nothing: 0.5
    felt like nothing: 0.5
    no effort needed: 0.5
    # exclamations of strain
    argh: 5
    aargh: 5
    ugh: 5
    urgh: 5
    ooft: 5
    whoa: 5
    wow: 5
    jeez: 5
    geez: 5
    blimey: 5
    crikey: 5
    gosh: 5
    # more of the same, probed on everyday wording
    torture: 8
    torturous: 8
    absolute torture: 8
    hell: 8
    hellish: 8
    sheer hell: 8
    absolute hell: 8
    pure hell: 8
    felt like hell: 8
    feel like hell: 8
    feels like hell: 8
    purgatory: 8
    a form of torture: 8
    burner: 6
    a burner: 6
    a leg burner: 6
    a lung buster: 6
    lung buster: 6
    a real burner: 6
    racing: 5
    heart is racing: 5
    pounding heart: 5
    racing heart: 5
    pulse racing: 5
    kicked my backside: 6
    kicked my behind: 6
    kicked my bum: 6
    kicked my rear: 6
    kicked my tail: 6
    kicked my butt good: 6
    kicked me: 6
    kicked the crap out of me: 6
    battered me: 6
    had to work hard: 6
    worked hard: 6
    had to work really hard: 6
    standing on my head: 1
    on my head: 1
    with one hand tied behind my back: 1
    with my hands tied: 1
    blindfolded: 1
    had to work: 4
    had to work a bit: 4
    had to try: 4
    just about maximal: 9
    about maximal: 9
    pretty much maximal: 9
    all but maximal: 9
    the top end: 9
    top end: 9
    the high end: 9
    high end: 9
    upper end: 9
    the upper end: 9
    top of my range: 9
    the lower end: 1.5
    lower end: 1.5
    low end: 1.5
    the low end: 1.5
    bottom end: 1.5
    no probs: 2
    no prob: 2
    nae bother: 2
    nae problem: 2
    no bovver: 2
    nailed it: 2
    smashed it: 2
    killed it: 2
    aced it: 2
    crushed it: 2
    owned it: 2
    breezed it: 2
    breezed through it: 2
    sailed through it: 2
    sailed through: 2
    hated it: 6
    hated that: 6
    hated every second: 6
    hated every minute: 6
    hated every bit: 6
    # words of dislike said of an exercise, and what it did to the patient
    dreadful: 6
    grim: 6
    nasty: 6
    horrid: 6
    rotten: 6
    miserable: 6
    wretched: 6
    vile: 6
    ghastly: 6
    shocking: 6
    dire: 6
    atrocious: 6
    unpleasant: 6
    hideous: 6
    evil: 6
    sadistic: 6
    cruel: 6
    a horror: 6
    horror show: 6
    a nasty one: 6
    overwhelming: 6
    overpowering: 6
    exhaust: 6
    very exhaust: 6
    tested me: 5
    stretched me: 5
    worked me: 5
    that worked me: 5
    made me sweat: 5
    make me sweat: 5
    got me sweating: 5
    challenged me: 5
    taxed me: 5
    am tire: 5
    i am tire: 5
    mild: 2
    soft: 2
    tame: 2
    a bit soft: 2
    not much of a challenge: 2
    not much of a workout: 2
    not a lot of effort: 2
    little effort: 2
    minimal effort: 2
    low effort: 2
    leisurely: 1
    restful: 1
    trivial: 1
    no challenge: 1
    no challenge at all: 1
    kid stuff: 1
    a walkover: 1
    walkover: 1
    a gentle stroll: 1
    half my max: 5
    half of my max: 5
    half my maximum: 5
    half effort: 5
    half of max: 5
    # capacity: whether it was only just managed, or more was left
    barely managed: 8
    barely managed it: 8
    only just managed: 8
    only just made it: 8
    only just: 8
    barely made it: 8
    barely got through: 8
    barely got through it: 8
    barely finished: 8
    could not have done much more: 8
    could not do much more: 8
    can not do much more: 8
    could not do many more: 8
    can not do many more: 8
    not much more in me: 8
    not much left in me: 8
    not much left in the tank: 8
    my body is done: 8
    my body said no: 8
    my body says no: 8
    body is done: 8
    in a bad way: 8
    had to fight: 6
    had to fight for: 6
    fought for: 6
    had to force: 6
    forced out: 6
    forcing it: 6
    had to really push: 6
    had to drag myself: 6
    made it through: 5
    got through it: 5
    got through: 5
    survived: 5
    i survived: 5
    could have kept going: 1.5
    could keep going a while: 1.5
    could go longer: 1.5
    could have gone longer: 1.5
    could have done twice as many: 1.5
    twice as many: 1.5
    got more in me: 1.5
    more in me: 1.5
    have got more in me: 1.5
    more in the tank: 1.5
    good for another: 1.5
    good for another set: 1.5
    up for another: 1.5
    ready for another: 1.5
    ready for another one: 1.5
    could do another: 1.5
    could do another set: 1.5
    happy to do more: 1.5
    oh my god: 5
    omg: 5
    oh dear: 5
    oh my: 5
    goodness me: 5
    good lord: 5
    lord: 5
    christ: 5
    christ almighty: 5
    jesus: 5
    bloody hell: 5
    yikes: 5
    holy cow: 5
    good grief: 5
    goodness: 5
    oh man: 5
    man alive: 5
    mother of god: 5
    sweet jesus: 5
    heavens: 5
    my word: 5
    golly: 5
    # a further round of regional forms (tired / easy / hard / sore)
    money for old rope: 1
    candy from a baby: 1
    a no brainer: 1
    no brainer: 1
    a bludge: 1
    bludge: 1
    cruisy: 1
    cruising: 1
    cruised it: 1
    cruised: 1
    a gimme: 1
    gimme: 1
    a slam dunk: 1
    slam dunk: 1
    easy street: 1
    a lay up: 1
    a mare: 6
    a ball breaker: 6
    ball breaker: 6
    a ballbuster: 6
    ballbuster: 6
    ball busting: 6
    a doozy: 6
    a tall order: 6
    tall order: 6
    not for the faint hearted: 6
    a real test: 6
    a proper test: 6
    more than moderate: 4
    above moderate: 4
    bit more than moderate: 4
    a bit more than moderate: 4
    over moderate: 4
    a little more than moderate: 4
    just over moderate: 4
    harder than moderate: 4
    moderate to hard: 4
    moderate plus: 4
    less than moderate: 2
    below moderate: 2
    under moderate: 2
    easier than moderate: 2
    sweat: 5
    i am sweat: 5
    very sweat: 5

  # middling answers: fine, okay, same as last time
  neutral:
    # neutral
    nothing major: 3
    nothing serious: 3
    fine: 3
    okay: 3
    ok: 3
    alright: 3
    all right: 3
    good: 3
    great: 3
    not bad: 3
    manageable: 3
    so so: 3
    moderate: 3
    no problem: 3
    no problems: 3
    decent: 3
    average: 3
    normal: 3
    steady: 3
    medium: 3
    reasonable: 3
    comfortable enough: 3
    just right: 3
    about right: 3
    # neutral: middling answers and "same as last time"
    middling: 3
    fair to middling: 3
    middle of the road: 3
    in between: 3
    in the middle: 3
    so and so: 3
    nothing special: 3
    can not complain: 3
    mustn t complain: 3
    not too shabby: 3
    not shabby: 3
    could be worse: 3
    same as last time: 3
    same as before: 3
    same as usual: 3
    about the same: 3
    the same: 3
    much the same: 3
    no different: 3
    not much different: 3
    as usual: 3
    ordinary: 3
    not too strenuous: 3
    fair: 3
    fairish: 3
    tolerable: 3
    bearable: 3
    doable: 3
    do able: 3
    sort of ok: 3
    workable: 3
    # more everyday forms: exclamations, comparatives with "a lot", symptoms
    same old: 3
    same old same old: 3
    peachy: 3
    hunky dory: 3
    tickety boo: 3
    could have been worse: 3
    no complaints: 3
    # and more of the same, from everyday speech on both sides of the Atlantic
    smooth: 2.5
    went smoothly: 2.5
    fine and dandy: 2.5
    very doable: 2.5
    a light workout: 2.5
    hanging in there: 2.5
    coping: 2.5
    getting on fine: 2.5
    no issues: 2.5
    all good: 2.5
    # further everyday forms
    nothing to write home about: 3
    like last week: 3
    like last time: 3
    like before: 3
    much like last week: 3
    nothing out of the ordinary: 3
    # middling: regional "fine"
    grand: 3
    meh: 3
    grand so: 3
    no worries: 3
    it was grand: 3
    she will be right: 3
    she is right: 3
    fair enough: 3
    it is what it is: 3
    does the job: 3
    did the job: 3
    all grand: 3
    mediocre: 3
    passable: 3
    same as: 3
    similar to: 3
    similar: 3
    no harder: 3
    no easier: 3
    the usual: 3
    like usual: 3
    much of a muchness: 3
    neither here nor there: 3
    not too hard not too easy: 3
    somewhere in the middle: 3
    middle of the scale: 3
    halfway: 3
    half way: 3
    # more of the same, probed on everyday wording
    brilliant: 3
    awesome: 3
    perfect: 3
    excellent: 3
    wonderful: 3
    fantastic: 3
    superb: 3
    smashing: 3
    ace: 3
    champion: 3
    class: 3
    magic: 3
    spot on: 3
    cracking: 3
    top notch: 3
    lush: 3
    mint: 3
    belter: 3
    what i expected: 3
    as expected: 3
    as i expected: 3
    about what i expected: 3
    about as expected: 3
    no worse: 3
    no better: 3
    not any worse: 3
    not any harder: 3
    not any easier: 3
    loved it: 3
    loved that: 3
    enjoyed it: 3
    enjoyed that: 3
    liked it: 3
    liked that: 3
    # a further round of regional forms (tired / easy / hard / sore)
    she is apples: 3
    she will be apples: 3
    more or less ok: 3
    more or less fine: 3

  # pain and body-part complaints
  pain:
    # pain (a twinge, stiffness, clicking: brief or mild sensations, 4, with niggle)
    twinge: 4
    twinged: 4
    twinges: 4
    twinging: 4
    pulled: 5
    pulling: 5
    tender: 5
    sore: 5
    aching: 5
    ache: 5
    aches: 5
    painful: 6
    pain: 6
    hurt: 6
    hurts: 6
    hurting: 6
    hurted: 6
    sharp pain: 6
    agony: 9
    agonising: 9
    agonizing: 9
    excruciating: 9
    # pain and body-part complaints: verbs of pain
    niggle: 4
    niggling: 4
    niggles: 4
    a niggle: 4
    twingy: 4
    achy: 4
    achey: 4
    tight: 4
    tightness: 4
    pinch: 4
    pinching: 4
    pinched: 4
    a pinch: 4
    strain: 4
    strained: 4
    straining: 4
    a strain: 4
    discomfort: 4
    complaining: 4
    protesting: 4
    grumbling: 4
    dull ache: 4
    a dull ache: 4
    a bit of pain: 4
    cramp: 4
    cramping: 4
    crampy: 4
    pins and needles: 4
    tingling: 4
    tingly: 4
    smarting: 5
    smarts: 5
    throbbing: 5
    throbs: 5
    throb: 5
    pounding: 5
    burning up: 5
    stinging: 5
    aching all over: 5
    it stings: 5
    stings: 5
    tweaked: 5
    jarred: 5
    twisted: 5
    clicking: 4
    grinding: 5
    hurting a bit: 5
    on fire: 6
    burning like mad: 6
    killing: 6
    screaming: 6
    screams: 6
    shooting pain: 6
    shooting: 6
    stabbing: 6
    stabbing pain: 6
    sharp: 6
    searing: 6
    in pain: 6
    a lot of pain: 6
    giving me grief: 6
    giving me gyp: 6
    giving me jip: 6
    playing up: 6
    acting up: 6
    killing me: 7
    is killing me: 7
    are killing me: 7
    in bits: 7
    crying out: 7
    stabbing feeling: 7
    knife: 7
    like a knife: 7
    unbearable pain: 7
    # more everyday forms: exclamations, comparatives with "a lot", symptoms
    stung: 5
    stinging a bit: 5
    smarted: 5
    # and more of the same, from everyday speech on both sides of the Atlantic
    ouch: 5
    ow: 5
    owch: 5
    owie: 5
    ooh ouch: 5
    twang: 5
    twanged: 5
    twangs: 5
    spasm: 5
    spasms: 5
    seized up: 5
    seizing up: 5
    locked up: 5
    gave way: 5
    giving way: 5
    bruised: 5
    nagging: 5
    nagging pain: 5
    gnawing: 5
    kills: 5
    it kills: 5
    # pain, body and symptoms
    stitch: 5
    a stitch: 5
    got a stitch: 5
    paining: 5
    pains: 5
    bruise: 5
    sprain: 5
    sprained: 5
    raw: 5
    burning sensation: 5
    a burn: 5
    sore now: 5
    stiffness: 4
    stiff now: 4
    creaky: 4
    creaking: 4
    crunchy: 4
    clicky: 4
    locking: 5
    gave out: 5
    giving out: 5
    achiness: 5
    numb: 4
    numbness: 4
    twitchy: 4
    twitching: 4
    sensitive: 4
    tingles: 4
    tweaky: 4
    pulled a muscle: 7
    pulled something: 7
    tore something: 7
    torn something: 7
    something went: 7
    something popped: 7
    popped: 7
    really hurts: 7
    hurts like hell: 7
    hurts like mad: 7
    killing me now: 7
    killer pain: 7
    # exclamations of strain
    ooh: 5
    oooh: 5
    ow ow: 5
    ouch ouch: 5
    yowch: 5
    youch: 5
    eek: 5
    # more of the same, probed on everyday wording
    a pull: 5
    pull: 5
    pulling a bit: 5
    tugging: 5
    a tug: 5
    clicked: 4
    clicks: 4
    click: 4
    a click: 4
    creaked: 4
    creaks: 4
    # words of dislike said of an exercise, and what it did to the patient
    nips: 4
    nipping: 4
    pinging: 4
    zinging: 4
    stiffening: 4
    stiffening up: 4
    tightening: 4
    tightening up: 4
    jolt: 5
    a jolt: 5
    jarring: 5
    shooting up: 5
    a shooting pain: 5
    sting: 5
    a sting: 5
    a bit of a sting: 5
    # a further round of regional forms (tired / easy / hard / sore)
    crook: 5
    gammy: 4
    dodgy: 4
    # what a joint or a muscle does when it is hurt
    flared up: 5
    flare up: 5
    flaring up: 5
    aggravated: 5
    swollen: 5
    inflamed: 5
    bothering me: 4
    giving me trouble: 5
    something pop: 7
    felt a pop: 7

  # tiredness, breathlessness, shaking
  fatigue:
    # fatigue
    tired: 5
    tiring: 5
    weary: 5
    shaking: 5
    shaky: 5
    sweating: 5
    sweaty: 5
    puffed: 5
    tiresome: 5
    fatigued: 5
    out of breath: 6
    breathless: 6
    worn: 6
    drained: 6
    wobbly: 6
    exhausted: 7
    exhausting: 7
    knackered: 7
    shattered: 7
    worn out: 7
    wiped out: 7
    dead tired: 7
    beat: 7
    # fatigue: idioms (British and American)
    flagging: 6
    starting to flag: 6
    beginning to flag: 6
    fading: 6
    running out of steam: 6
    out of steam: 6
    losing steam: 6
    losing puff: 6
    out of puff: 6
    puffed out: 6
    winded: 6
    heavy legs: 6
    heavy arms: 6
    arms like lead: 6
    arm like lead: 6
    jelly: 6
    like jelly: 6
    gone to jelly: 6
    feeling it: 6
    feel it now: 6
    felt it: 6
    sleepy: 6
    drowsy: 6
    lethargic: 6
    sluggish: 6
    a bit done: 6
    whacked: 6
    jiggered: 6
    fagged: 6
    running on empty: 7
    on empty: 7
    empty: 7
    running on fumes: 7
    on fumes: 7
    took it out of me: 7
    takes it out of me: 7
    taken it out of me: 7
    taken a lot out of me: 7
    took a lot out of me: 7
    dead on my feet: 7
    dog tired: 7
    bone tired: 7
    ready to drop: 7
    fit to drop: 7
    all in: 7
    done in: 7
    spent: 7
    pooped: 7
    bushed: 7
    zonked: 7
    wiped: 7
    whacked out: 7
    tuckered: 7
    tuckered out: 7
    cream crackered: 7
    cream crackers: 7
    pooped out: 7
    beat up: 7
    beaten: 7
    gassed: 7
    blown: 7
    washed out: 7
    burnt out: 7
    burned out: 7
    frazzled: 7
    kaput: 7
    had it: 7
    i am done: 7
    i am finished: 7
    wrecked: 7
    destroyed: 7
    ruined: 7
    broken: 7
    fried: 7
    toast: 7
    nothing left: 8
    nothing left in the tank: 8
    nothing in the tank: 8
    tank is empty: 8
    on my last legs: 8
    last legs: 8
    completely spent: 8
    totally spent: 8
    running on nothing: 8
    can barely move: 8
    can hardly move: 8
    could barely move: 8
    could hardly move: 8
    can barely lift: 8
    can hardly lift: 8
    stick a fork in me: 8
    done for: 8
    out for the count: 8
    # more everyday forms: exclamations, comparatives with "a lot", symptoms
    knackering: 7
    shattering: 7
    wiping: 7
    like spaghetti: 6
    spaghetti: 6
    like noodles: 6
    noodles: 6
    like rubber: 6
    rubbery: 6
    like lead: 6
    made of lead: 6
    lead weights: 6
    # and more of the same, from everyday speech on both sides of the Atlantic
    sapped: 7
    fagged out: 7
    creased: 7
    goosed: 7
    banjaxed: 7
    out of gas: 7
    ran out of gas: 7
    out of juice: 7
    running out of juice: 7
    no energy: 7
    zero energy: 7
    no energy left: 7
    could sleep for a week: 7
    ready for bed: 7
    need a nap: 7
    need a lie down: 7
    ready for a lie down: 7
    dead beat: 7
    can barely keep my eyes open: 7
    pushed to the limit: 7
    pushed to my limit: 7
    # regional fatigue idioms: Irish, Scottish, Australian, New Zealand, American
    bolloxed: 7
    bollixed: 7
    bollocksed: 7
    buggered: 7
    rooted: 7
    stuffed: 7
    cooked: 7
    fecked: 7
    flattened: 7
    wasted: 7
    i am dead: 7
    am dead: 7
    dead now: 7
    hanging: 7
    i am hanging: 7
    jaded: 7
    bet: 7
    whupped: 7
    whipped: 7
    whooped: 7
    plumb tuckered: 7
    worn to a frazzle: 7
    run ragged: 7
    ran ragged: 7
    done me in: 7
    did me in: 7
    knocked me out: 7
    knocked it out of me: 7
    knocked the stuffing out of me: 7
    knocked me for six: 7
    took the wind out of me: 7
    took the wind out of my sails: 7
    dying: 7
    i am dying: 7
    dying here: 7
    legs have gone: 7
    legs are gone: 7
    my legs went: 7
    legs went: 7
    dead legs: 7
    like a wet rag: 7
    like a zombie: 7
    no power: 7
    no strength: 7
    no power left: 7
    no strength left: 7
    no gas left: 7
    nothing left to give: 7
    zapped: 7
    fit for nothing: 7
    good for nothing: 7
    ready to collapse: 7
    out on my feet: 7
    on my knees: 7
    floored: 7
    flaked out: 7
    conked out: 7
    i am done like dinner: 8
    nearly did me in: 8
    almost did me in: 8
    nearly done me in: 8
    done like dinner: 8
    done like a dinner: 8
    i am dying here: 8
    could not lift a finger: 8
    can not feel my legs: 8
    can not feel my arms: 8
    could sleep for a year: 8
    tiredness: 5
    fatigue: 5
    heavy eyes: 5
    a bit done in: 5
    running low: 5
    low on energy: 5
    flagging a bit: 5
    lagging: 5
    limp: 5
    floppy: 5
    trembling: 5
    shaking legs: 5
    legs shaking: 5
    legs are shaking: 5
    arms are shaking: 5
    quivering: 5
    # more of the same, probed on everyday wording
    in flitters: 7
    shot: 7
    i am shot: 7
    totally shot: 7
    can not breathe: 7
    could not breathe: 7
    legs are dead: 7
    arms are dead: 7
    legs feel dead: 7
    arms feel dead: 7
    dead arms: 7
    out of me: 7
    took everything out of me: 7
    took the life out of me: 7
    took the stuffing out of me: 7
    knocked the wind out of me: 7
    sucked the life out of me: 7
    wobble: 5
    a wobble: 5
    wobbling: 5
    a bit of a wobble: 5
    unsteady: 5
    off balance: 5
    need to lie down: 7
    have to lie down: 7
    must lie down: 7
    wabbit: 7
    puggled: 7
    fair puggled: 7
    forfochen: 7
    knackert: 7
    shagged: 7
    shagged out: 7
    hanging out of my hole: 7
    feel that tomorrow: 5
    feel it tomorrow: 5
    feel that in the morning: 5
    feel it in the morning: 5
    will be sore tomorrow: 5
    be stiff tomorrow: 5
    # words of dislike said of an exercise, and what it did to the patient
    groggy: 6
    woozy: 6
    listless: 6
    enervated: 6
    worn down: 6
    run down: 6
    overtired: 6
    beaten up: 6
    getting to me: 5
    got to me: 5
    # capacity: whether it was only just managed, or more was left
    that is me finished: 7
    me finished: 7
    that is me done: 7
    me done: 7
    # a further round of regional forms (tired / easy / hard / sore)
    bone weary: 7
    blowing a gale: 7
    done up: 7
    wrung out: 7
    ready for my bed: 7
    cactus: 7
    i am cactus: 7
    smoked: 7
    i am smoked: 7
    in a heap: 7
    in pieces: 7
    i am killed: 7
    killed: 7
    kilt: 7
    i am kilt: 7
    blown out: 7
    all done: 7
    knackered out: 7
    tired out: 7
    worn to the bone: 7
    out of it: 7
    i am flat: 7
    feeling flat: 7
    tapped out: 8
    tapped: 8
    hit a wall: 8
    gassed out: 8
    petered out: 6
    sucking wind: 6
    dragging: 6
    dragging myself: 6
    running out of puff: 6
    so done: 7
    am so done: 7
    i am so done: 7
    done now: 7
    i am done now: 7

  # a rest, a drink, to stop
  need:
    # needs: a drink asked for mid-session is a pause the patient needs, as a rest (6)
    need a drink: 6
    could do with a drink: 6
    need some water: 6
    drink of water: 6
    need water: 6
    give me a minute: 5
    give me a moment: 5
    need a minute: 5
    need a moment: 5
    catch my breath: 5
    need a rest: 6
    need a break: 6
    have a break: 6
    have a rest: 6
    take a break: 6
    take a rest: 6
    could do with a rest: 6
    could do with a break: 6
    need to rest: 6
    stop for a bit: 6
    need to stop: 7
    want to stop: 7
    can we stop: 7
    could we stop: 7
    stop now: 7
    # more everyday forms: exclamations, comparatives with "a lot", symptoms
    dizzy: 7
    light headed: 7
    lightheaded: 7
    feel faint: 7
    feeling faint: 7
    pass out: 7
    passing out: 7
    nauseous: 7
    queasy: 7
    feel sick: 7
    feeling sick: 7
    see stars: 7
    seeing stars: 7
    # and more of the same, from everyday speech on both sides of the Atlantic
    time out: 5
    let me rest: 5
    hold on: 5
    give me five: 5
    break please: 5
    can i have some water: 5
    water please: 5
    one sec: 5
    just a sec: 5
    # further everyday forms
    collapse: 9
    going to collapse: 9
    about to collapse: 9
    keel over: 9
    going to faint: 9
    drop dead: 9
    # needs: to sit down, to recover
    could do with a sit down: 6
    need a sit down: 6
    need to sit: 6
    need to sit down: 6
    have a sit down: 6
    sit down: 6
    need a breather: 6
    could do with a breather: 6
    a breather: 6
    breather: 6
    need a sec: 6
    need a second: 6
    give me a sec: 6
    give me a second: 6
    hang on a minute: 6
    let me catch my breath: 6
    get my breath back: 6
    getting my breath back: 6
    # capacity: whether it was only just managed, or more was left
    just about managed: 7
    just about managed it: 7
    just about made it: 7
    just about got through: 7
    just managed: 7
    just made it: 7
    managed just: 7
    enough for me: 7
    that is enough: 7
    had enough: 7
    i have had enough: 7
    enough now: 7
    that was enough: 7
    no more please: 7
    please no more: 7
    no more for me: 7
    no more of that: 7
    # a further round of regional forms (tired / easy / hard / sore)
    need a proper rest: 7
    need a good rest: 7
    need a long rest: 7
    need a real rest: 7
    need a proper break: 7
    need a good sit down: 7
    need a proper sit down: 7

# Phrases that carry no exertion although they contain a cue: "hard to say" is a hedge, and
# its words are used up (no cue is read from them).
hedges:
  - hard to say
  - for goodness sake
  - for goodness sakes
  - hard to tell
  - difficult to say
  - difficult to tell
  - tough to say
  - tough call
  - hard to know
  - do not know
  - not sure
  - good question
  - fair play
  - not much more
  - nothing more than that
  - no more than that
  - tired of
  - sick of
  - sick and tired of
  - fed up
  - easy come
  - easy go
  - as hell
  - how many more
  - how much more
  - how many left
  - thank you
  - thanks
  - nothing more
  - nothing else
  - nothing more to say
  - not going to lie
  - to be honest
  - no idea
  - hard to explain
  - difficult to explain
  - hard to describe
  - easy to say

# Steps away from moderate (3): one step is +2 for effort up to "hard", +1 otherwise, and -1
# below moderate (so "very hard" = 7, "very painful" = 7, "very light" = 1). A repeated
# intensifier adds half as much again ("very very hard" = 8).
intensifiers:
  very: 1
  really: 1
  so: 1
  too: 1
  super: 1
  real: 1
  properly: 1
  seriously: 1
  terribly: 1
  awfully: 1
  proper: 1
  extremely: 2
  incredibly: 2
  absolutely: 1.5
  totally: 1.5
  utterly: 2
  exceptionally: 2
  pretty: 0.5
  rather: 0.5
  bloody: 1
  dead: 1
  hella: 1
  wicked: 1
  mighty: 1
  damn: 1
  darn: 1
  right: 1
  much: 1
  way: 1
  completely: 1.5
  insanely: 2
  ridiculously: 2
  massively: 1.5
  plumb: 0
  truly: 1
  quite: 0
  fairly: 0
  relatively: 0
  crazy: 1
  mad: 1
  stupid: 1
  ridiculous: 1
  freaking: 1
  fricking: 1
  flipping: 1
  friggin: 1
  frigging: 1
  effing: 1
  fecking: 1
  bleeding: 1
  damned: 1
  majorly: 1
  unbelievably: 2
  horribly: 1
  painfully: 1
  brutally: 1.5
  fierce: 1
  savagely: 1.5
  hugely: 1.5
  enormously: 1.5
  immensely: 1.5
  especially: 1
  particularly: 1
  awful: 1
  sick: 1
  stupidly: 1
  crazily: 1
  madly: 1
  wickedly: 1
  loads: 1
  lots: 1
  heaps: 1
  miles: 1
  tons: 1
  far: 1
  pure: 1
  reet: 1

# Words that soften a cue towards moderate: "a bit tired" = 4, "a little difficult" = 4.
attenuators: [
  bit, little, slightly, somewhat, mildly, touch, kind, sort, kinda, sorta, tad, mostly,
  wee, smidge, fraction, almost, nearly, moderately, reasonably, partly, lowkey, slight,
  minor, small, marginally, semi, close
]

# Words that turn a cue round: "wasn't hard" = 2, "no pain" = 2, "not easy" = 4.
negators: [
  not, never, 'no', nothing, without, neither, nor, nowhere, hardly, barely
]

# "not too bad", "not that hard", "not very difficult": moderate rather than easy.
mild_negation: [
  too, that, very, so, overly, terribly, really, the, all, particularly
]

# With one of these (or a body part) in the clause, "weak" is about the patient (fatigue 5),
# not the CR10 anchor "weak" (2): "I feel weak", "my arm is weak".
fatigue_weak: [
  feel, feels, felt, feeling, am, arm, arms, legs, leg, gone, go, went, shoulder, hand,
  hands, knees, getting, me
]

# Body parts: a complaint about one is a pain cue ("my shoulder is complaining").
body_parts: [
  arm, arms, shoulder, shoulders, elbow, elbows, wrist, wrists, hand, hands, finger,
  fingers, neck, back, knee, knees, hip, hips, leg, legs, thigh, thighs, calf, calves,
  ankle, ankles, foot, feet, muscle, muscles, joint, joints, chest, side, tummy, stomach,
  biceps, triceps, forearm, forearms, shin, shins, hamstring, hamstrings, groin, spine, bum,
  heart, lungs, quads, glutes, core, abs, toe, toes, thumb, thumbs, heel, heels, rib, ribs,
  head, jaw, collarbone
]

# After a cue, these make it a comparison ("harder than last week", "easier than before"):
# relative to an unknown baseline, so its score is kept away from the extremes.
comparative_after: [
  than, compared, as
]

# Things that are not the exercise: with only a mild cue, "the weather is lovely" is off-
# topic, not a light effort; a strong cue in a clause that names one is about it, not the
# exercise.
off_topic_words: [
  weather, sun, sunny, rain, raining, outside, tonight, lunch, dinner, breakfast, tea,
  coffee, biscuit, food, telly, tv, television, programme, show, football, game, match,
  news, wife, husband, daughter, son, grandson, granddaughter, grandchildren, children,
  family, friend, friends, cat, dog, garden, bus, taxi, car, doctor, nurse, name, screen,
  robot, music, song, radio, phone, hair, dress, shoes, holiday, traffic, film, films,
  movie, movies, exam, exams, quiz, rugby, cricket, golf, tennis, team, teams, referee,
  season, league, neighbour, neighbours, neighbor, neighbors, chat, gossip, soup, tomatoes,
  vegetables, fruit, bread, shopping, supermarket, shop, prices, bills, government,
  politics, election, job, boss, office, colleague, journey, flight, parking, queue,
  glasses, book, novel, crossword, puzzle, sudoku, church, sermon, concert, pub, party,
  wedding, funeral, appointment, dentist, kids, grandkids, grandkid, sister, brother,
  mother, mum, mom, dad, father, nephew, niece, cousin, carer, baby, puppy, kitten, parrot,
  budgie, horse, horses, race, races, referendum, series, episode, soap, opera, theatre,
  cinema, life, ageing, aging, sleep, machine, computer, tablet, device, wifi, internet,
  battery, strike, strikes, war, queen, king, council, tax, taxes, price, cost, minister
]

# Words that tie an answer to the exercise: with one in the sentence, a cue is about it even
# if the grandson or the weather comes up too.
exercise_words: [
  exercise, exercises, set, sets, rep, reps, repetition, repetitions, workout, session,
  routine, round, rounds, squat, squats, lift, lifts, lifting, stretch, stretches,
  stretching, movement, movements, physio, training, those, these, weights, band, bands
]

# "hard to find", "easy to forget" are not about effort; "hard to lift", "easy to do" are (the
# verb after "to" is one of these).
exertion_verbs: [
  do, doing, keep, finish, lift, hold, move, manage, breathe, carry, go, get, push, bend,
  stand, walk, raise, complete, continue, stretch, straighten, reach, climb, sit, kneel,
  grip, squeeze, balance, control, start, begin, breath, stay
]

# Spoken and texted forms, read as the words they stand for ("outta" is "out of", "af" is "as
# hell"); an empty expansion drops the word ("tbh", "lol").
spoken_forms:
  outta: out of
  outa: out of
  gonna: going to
  wanna: want to
  gotta: got to
  af: as hell
  aight: alright
  ight: alright
  alrite: alright
  allright: alright
  okey: okay
  okie: okay
  okish: okay ish
  prob: probably
  probs: probably
  def: definitely
  defo: definitely
  deffo: definitely
  tho: though
  altho: although
  abit: a bit
  alot: a lot
  lil: little
  rly: really
  realy: really
  v: very
  bare: very
  hella: very
  mega: very
  uber: very
  totes: totally
  sooo: so
  tuff: tough
  ruff: rough
  gud: good
  ez: easy
  ezy: easy
  ezpz: easy peasy
  luv: love
  thru: through
  nite: night
  rlly: really
  sik: sick
  tbh: ''
  ngl: ''
  imo: ''
  lol: ''
  tbf: ''
  mate: ''
  innit: ''
  eh: ''
  like: like

# Pain cues (listed under cues: pain above) that are strong pain by themselves, whatever
# their modifiers: sharp, stabbing or shooting pain, agony, an injury felt as it happened.
# Any other pain cue is strong when raised to 7 or more ("very painful", "really hurts").
# The reading of pain is apart from exertion (physio_dsl/perception/pain.py).
strong_pain: [
  sharp pain, sharp, shooting pain, shooting, a shooting pain, stabbing, stabbing pain,
  stabbing feeling, searing, excruciating, agony, agonising, agonizing, killing, killing me,
  is killing me, are killing me, killing me now, killer pain, unbearable pain, knife,
  something pop, felt a pop,
  like a knife, pulled a muscle, pulled something, tore something, torn something,
  something went, something popped, popped, screaming, screams, crying out, a lot of pain
]

# Cues of another kind (listed under cues above) that report pain when said of a body part:
# "my shoulder is burning", "my hip is stiff" are mentioned pain; "it was a burner" is not.
# The exertion they give is unchanged.
pain_sensations: [
  burning, burns, stiff, uncomfortable
]

# What a speech recogniser writes for a word of the scale or a number word ("heart" for
# "hard", "a for" for "a four") is in confusions.yaml beside this file.

# Small words inside phrases ("hard to tell", "out of breath"): known, so never corrected, but
# never the word a slip is taken for ("telly" is not "tell").
function_words: [
  about, after, again, all, also, and, any, are, back, been, before, being, but, can, could,
  did, does, down, each, even, ever, every, from, gets, give, going, have, here, into, just,
  keep, kept, know, like, made, make, many, more, must, need, next, only, other, over, same,
  should, some, such, take, than, that, them, then, there, these, they, thing, this, those,
  through, tell, told, want, was, well, were, what, when, will, with, would, your, you
]

# Everyday words the English word lists lack: known, so never corrected.
known_words: [
  telly, footy, brekkie, cuppa, mum, nan, nana, nanna, grandad, grandma, granny, gran, mam,
  mammy, da, pint, pints, ya, yeah, yep, yup, nope, okay, alright, gonna, wanna, robot, tbh,
  lol
]
