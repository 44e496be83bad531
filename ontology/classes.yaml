# The class taxonomy of pomdpc building blocks (source of ontology/pomdpc.owl).
#
# Each class declares the parameters its instances carry (type, default, doc) and the rule
# it applies: a list of op templates, expanded by compiler.upper.expand for every scenario rule that
# names an instance of the class. Subclasses inherit declarations and templates (root first).
# Template language (docs/ontology.md): "$param" is a parameter of the block instance,
# "$peer.x" / "$location.x" / "$target.x" / "$object.x" a parameter of a rule argument,
# arithmetic on numbers is allowed ("1 - $successProbability"), "foreach: $table" repeats an
# op for every entry ("$each.key", "$each.value", "$each.FIELD"), "if: EXPR" drops the op when
# EXPR is 0 or empty. "scope: action" marks ops
# written once per action the block creates (whole-row action costs, seed 002 IV.E) instead of
# once per rule, and never restricted by the rule's arguments.
# Regenerate the OWL file after editing: python -m ontology.build

BuildingBlock:
  comment: >-
    Anything a scenario rule can name in its first position. A block creates robot actions
    and names the lower-tier functions (seed 002 IV.F) that write its part of T, O and R.

Idle:
  parent: BuildingBlock
  comment: >-
    Doing nothing now. Seed 002 IV.A: idling has to be a distinct action present in every
    scenario, since decision making always needs the option to choose "do nothing".
  parameters:
    action: {type: name, default: idle, doc: the POMDP action this block creates}
    cost: {type: number, default: 0.0, doc: cost per step (a whole R row)}
  ops:
    - {scope: action, function: add, table: R, actions: $action, params: {value: -$cost}}

Interaction:
  parent: BuildingBlock
  comment: >-
    A spoken exchange with a person; each instance creates one robot utterance as an action.
    Costs in HRI depend mostly on the annoyance potential and the time an action takes.
  parameters:
    action: {type: name, doc: the POMDP action (robot utterance) this block creates}
    cost: {type: number, default: 1.0, doc: annoyance and time cost per use (a whole R row)}
    costCategory: {type: name, default: other, doc: "reward category of the cost (seed 002 V scores reassurance apart)"}
  ops:
    - {scope: action, function: add, table: R, actions: $action, params: {value: -$cost, category: $costCategory}}

Dialog:
  parent: Interaction
  comment: >-
    A dialog act: in the states `condition` selects, the person responds with probability
    successProbability (scaled by the peer's engagement) and the state changes by `outcome`,
    the other modalities keeping their value (frame axiom). Composes with earlier effects.
  parameters:
    condition: {type: table, doc: "state restriction where the act can succeed, e.g. {dialog: NoDialog}"}
    outcome: {type: table, doc: "effect on the end state, e.g. {dialog: Greeted}"}
    successProbability: {type: probability, doc: share of people who respond (user study)}
  ops:
    - function: effect
      table: T
      actions: $action
      rows: $condition
      params: {effect: $outcome, probability: $successProbability * $peer.engagement}

Introduction:
  parent: Dialog
  comment: >-
    The robot greets a person who faces it; seed 002 IV.D: on average 80% of the people join
    the dialog, 20% ignore the robot.
  parameters:
    condition: {type: table, default: {dialog: NoDialog, activity: Facing}, doc: whom the robot greets}
    outcome: {type: table, default: {dialog: Greeted}, doc: the person joins the dialog}

WishRequest:
  parent: Dialog
  comment: The robot offers to bring something and the person states a wish.
  parameters:
    condition: {type: table, default: {dialog: Greeted, activity: Facing}, doc: an attentive person in dialog}
    outcome: {type: table, default: {dialog: WishCup}, doc: the person asks for a cup}

Farewell:
  parent: Dialog
  comment: The robot ends the dialog politely; the person turns away.
  parameters:
    outcome: {type: table, default: {dialog: NoDialog, activity: Passing}, doc: dialog over}

DestinationRequest:
  parent: Interaction
  comment: >-
    The robot asks where to deliver; the person answers by speech and a pointing gesture
    (seed 002 V). With probability successProbability x peer responsiveness the person
    answers, choosing answer k with its share; otherwise nothing changes. Written as `set`
    on rows that are still the frame axiom, so it must precede other ops on the same action.
  parameters:
    condition: {type: table, doc: where the question can be answered}
    answers: {type: table, doc: "answer -> {effect: {...}, share: p}; the shares sum to 1"}
    successProbability: {type: probability, doc: probability that the person answers}
  ops:
    - function: set
      table: T
      actions: $action
      rows: $condition
      params: {effect: {}, value: 1 - $successProbability * $peer.responsiveness}
    - foreach: $answers
      function: set
      table: T
      actions: $action
      rows: $condition
      params:
        effect: $each.effect
        value: $successProbability * $peer.responsiveness * $each.share

Reassurance:
  parent: Interaction
  comment: >-
    Asking back when unsure (seed 002 V: "If unsure, the robot may request a destination
    again"; "Reassurance indicates penalties for asking the interacting person about wishes
    again, because the robot believes, it has not sufficiently understood the human"). Effect:
    in the states whose dialog value is a key of `repeats`, the person repeats the answer with
    repeatProbability and the end state changes by that key's effect (the waiter's person
    points again, so the gesture, lowered meanwhile by Pointing, is seen once more); the
    repeated answer is heard through the recogniser the scenario gives the action (the
    waiter's repeat is clearer than the first answer, SpeechRecognition3), so the belief
    about the destination sharpens. Its cost is the annoyance of asking again, a whole R row
    in category `reassurance`: seed 002 IV.E, such information-gain questions "are reduced to
    a suitable level, but not totally suppressed".
  parameters:
    repeats: {type: table, doc: "dialog value -> effect of repeating it, e.g. {DestLeft: {activity: PointLeft}}"}
    repeatProbability: {type: probability, doc: probability that the person repeats}
    cost: {type: number, default: 2.0, doc: annoyance of asking again}
    costCategory: {type: name, default: reassurance, doc: the reward category of asking again}
  ops:
    - foreach: $repeats
      function: effect
      table: T
      actions: $action
      rows: {dialog: $each.key}
      params: {effect: $each.value, probability: $repeatProbability}

Navigation:
  parent: BuildingBlock
  comment: Moving the robot between regions of the navigation modality.
  parameters:
    action: {type: name, doc: the POMDP action this block creates}
    cost: {type: number, default: 1.0, doc: time cost per use}
  ops:
    - {scope: action, function: add, table: R, actions: $action, params: {value: -$cost}}

Drive:
  parent: Navigation
  comment: >-
    Drive to the rule's target region (seed 002 IV.A: "a drive action will likely move the
    robot to another region"). Effect: from the rule's location (and condition) the robot
    ends in the target region, the other modalities unchanged, except that with
    glitchProbability it stops short in glitchRegion (navigation glitches are stochastic,
    seed 002 V). Reward: the time cost, a whole R row (category `other`).
  parameters:
    condition: {type: table, default: {}, doc: extra restriction of the from-states}
    glitchProbability: {type: probability, default: 0.0, doc: chance of stopping short}
    glitchRegion: {type: name, default: "", doc: where the robot stops short}
  ops:
    - {function: frame, table: T, actions: $action, rows: $condition, params: {effect: {$target.variable: $target.value}}}
    - function: effect
      if: $glitchProbability
      table: T
      actions: $action
      rows: $condition
      cols: {$target.variable: $target.value}
      params: {effect: {$target.variable: $glitchRegion}, probability: $glitchProbability}

Manipulation:
  parent: BuildingBlock
  comment: Grasping and handing over objects (sequenced programs behind one symbolic action).
  parameters:
    action: {type: name, doc: the POMDP action this block creates}
    cost: {type: number, default: 2.0, doc: time cost per use}
  ops:
    - {scope: action, function: add, table: R, actions: $action, params: {value: -$cost}}

Fetch:
  parent: Manipulation
  comment: >-
    Fetch the rule's object for an expressed wish (seed 002 V: "When requested, it fetches a
    cup"). Effect: in the states `condition` selects (the wish was expressed) at the rule's
    location, the robot drives to where the object is stored, grasps it and brings it to the
    target region; the grasp fails with 1 - object.graspProbability (the robot stays at the
    store) and the drive back stops short with glitchProbability. Elsewhere nothing moves.
    Rewards (seed 002 V scores "correct and incorrect fulfillment of wishes" concerning
    fetching; category `fetching`): fetching where no wish was expressed loses `penalty` (a
    whole R row, lifted where `condition` holds at the rule's location); fetching for the
    wish earns `reward` when the object reaches the target, R(s, a) = reward x
    graspProbability x (1 - glitchProbability), so a retry after a failure earns only what the
    failure did not. Besides, the time cost (category `other`).
  parameters:
    condition: {type: table, doc: "when the robot fetches, e.g. {dialog: WishCup}"}
    glitchProbability: {type: probability, default: 0.0, doc: chance of stopping short}
    glitchRegion: {type: name, default: "", doc: where the robot stops short}
    reward: {type: number, default: 0.0, doc: reward of a fetch that serves the wish (once the object is there)}
    penalty: {type: number, default: 0.0, doc: cost of fetching where no wish was expressed}
  ops:
    - {scope: action, if: $penalty, function: add, table: R, actions: $action, params: {value: -$penalty, category: fetching}}
    - function: add
      if: $penalty + $reward
      table: R
      actions: $action
      rows: $condition
      params:
        value: $penalty + $reward * $object.graspProbability * (1 - $glitchProbability)
        category: fetching
    - {function: frame, table: T, actions: $action, rows: $condition, params: {effect: {$target.variable: $target.value}}}
    - function: effect
      if: 1 - $object.graspProbability
      table: T
      actions: $action
      rows: $condition
      cols: {$target.variable: $target.value}
      params: {effect: {$target.variable: $object.storedAt}, probability: 1 - $object.graspProbability}
    - function: effect
      if: $glitchProbability
      table: T
      actions: $action
      rows: $condition
      cols: {$target.variable: $target.value}
      params: {effect: {$target.variable: $glitchRegion}, probability: $glitchProbability}

Deliver:
  parent: Manipulation
  comment: >-
    Bring the held object to the target region and hand it over (seed 002 V: "The cup is then
    delivered to the perceived destination"). Effect: in the states whose dialog value is
    `goal` or one of `wrong` (a destination was given) at the rule's location, the robot ends
    in the target region and the end state changes by `afterwards`; elsewhere nothing moves.
    Rewards (category `delivery`; seed 002 IV.E: goals as single entries, superimposed on the
    action costs): `reward` where the person asked for this target, `-penalty` where they
    asked for another one; besides, the time cost (category `other`).
  parameters:
    goal: {type: name, doc: dialog value meaning "deliver to this target"}
    wrong: {type: names, doc: dialog values meaning another target}
    reward: {type: number, doc: reward of a correct delivery}
    penalty: {type: number, doc: cost of a delivery to the wrong place}
    afterwards: {type: table, default: {dialog: NoDialog}, doc: effect of handing over besides moving}
  ops:
    - function: frame
      table: T
      actions: $action
      rows: {dialog: [$goal, $wrong]}
      params: {effect: {$target.variable: $target.value}}
    - function: effect
      table: T
      actions: $action
      rows: {dialog: [$goal, $wrong]}
      params: {effect: $afterwards, probability: 1.0}
    - {function: add, table: R, actions: $action, rows: {dialog: $goal}, params: {value: $reward, category: delivery}}
    - {function: add, table: R, actions: $action, rows: {dialog: $wrong}, params: {value: -$penalty, category: delivery}}

Perception:
  parent: BuildingBlock
  comment: >-
    A perceptive component and the observation model of one modality, built from a similarity
    metric: O(i, j) = m(i, j) / sum_j m(i, j) (seed 002 IV.C). Single-modality models are
    combined into the product observation space by the upper tier.
  parameters:
    variable: {type: name, doc: the state (and mirrored observation) variable perceived}
    actions: {type: names, default: ["*"], doc: actions under which the percept is informative}

Localisation:
  parent: Perception
  comment: Laser-scanner self-localisation over the navigation regions.
  parameters:
    variable: {type: name, default: navigation, doc: the navigation variable}
    accuracy: {type: probability, doc: probability of reporting the true region}
  ops:
    - {function: similarity, table: O, actions: $actions, params: {metrics: {$variable: {accuracy: $accuracy}}}}

SpeechRecognition:
  parent: Perception
  comment: >-
    Speech recognition delivering a distribution over utterances. The metric comes from an
    experimentally acquired confusion table when one is given, otherwise from the phonetic
    distance of the utterance texts (seed 002 IV.C, [17]).
  parameters:
    variable: {type: name, default: dialog, doc: the spoken-dialog variable}
    utterances: {type: table, doc: dialog value -> the utterance that reaches it}
    confusionTable: {type: name, default: "", doc: YAML confusion table (path relative to building_blocks/)}
    sharpness: {type: number, default: 4.0, doc: "phonetic metric m = exp(-sharpness * distance)"}
    floor: {type: number, default: 0.0, doc: background confusion added to every metric entry}
    cutoff: {type: number, default: 0.0, doc: phonetic similarities below it are 0 (never confused)}
  ops:
    - function: similarity
      table: O
      actions: $actions
      params:
        metrics:
          $variable: {speech: {utterances: $utterances, confusion: $confusionTable, sharpness: $sharpness, floor: $floor, cutoff: $cutoff}}

ActivityRecognition:
  parent: Perception
  comment: >-
    Human body activity recognition (time-of-flight camera, SVM classification). The metric
    over activities uses their feature sets and the SVM margins between them, with scale
    factor alpha (seed 002 IV.C).
  parameters:
    variable: {type: name, default: activity, doc: the human-activity variable}
    features: {type: table, doc: activity -> list of important features}
    margins: {type: table, default: {}, doc: "activity -> {activity: SVM margin}, symmetric"}
    defaultMargin: {type: number, default: 2.0, doc: margin of pairs not listed}
    alpha: {type: number, default: 1.0, doc: scale factor of the margin}
    floor: {type: number, default: 0.01, doc: background confusion added to every metric entry}
  ops:
    - function: similarity
      table: O
      actions: $actions
      params:
        metrics:
          $variable: {activity: {features: $features, margins: $margins, defaultMargin: $defaultMargin, alpha: $alpha, floor: $floor}}

ConstantPercept:
  parent: Perception
  comment: >-
    A modality that yields one fixed percept under the given actions or places: the speech
    recogniser hears silence when the robot asked nothing, the camera sees nobody when the
    person is out of view. As uninformative as a uniform percept, with one outcome only.
  parameters:
    percept: {type: name, doc: the value always perceived}
  ops:
    - {function: similarity, table: O, actions: $actions, params: {metrics: {$variable: {constant: $percept}}}}

HumanBehaviour:
  parent: BuildingBlock
  comment: >-
    What people do on their own, during any robot action (seed 002 IV.D: human behaviour leads
    to transitions even while the robot idles). Applied after the action effects, it composes
    with them (lower-tier `effect`), so several behaviours superimpose in rule order.
  parameters:
    during: {type: names, default: ["*"], doc: the actions during which it happens}
    probability: {type: probability, doc: chance per decision step}
    when: {type: table, doc: end states (so far) where it can happen}
    result: {type: table, doc: effect on those end states}
  ops:
    - {function: effect, table: T, actions: $during, cols: $when, params: {effect: $result, probability: $probability}}

Arrival:
  parent: HumanBehaviour
  comment: A person enters the scene.
  parameters:
    when: {type: table, default: {activity: Absent}, doc: nobody there}
    result: {type: table, default: {activity: Passing, dialog: NoDialog}, doc: someone passes by}

Attention:
  parent: HumanBehaviour
  comment: A passing person turns to face the robot.
  parameters:
    when: {type: table, default: {activity: Passing}, doc: a passing person}
    result: {type: table, default: {activity: Facing}, doc: now facing the robot}

Leaving:
  parent: HumanBehaviour
  comment: The person leaves; any dialog with them ends.
  parameters:
    when: {type: table, default: {activity: [Passing, Facing, PointLeft, PointRight]}, doc: someone there}
    result: {type: table, default: {activity: Absent, dialog: NoDialog}, doc: gone}

Pointing:
  parent: HumanBehaviour
  comment: A pointing person lowers the arm again (the gesture is visible only for a while).
  parameters:
    when: {type: table, default: {activity: [PointLeft, PointRight]}, doc: pointing}
    result: {type: table, default: {activity: Facing}, doc: arm lowered}

Interruption:
  parent: HumanBehaviour
  comment: >-
    A second person enters and distracts the first one: a facing person looks away (seed 002
    IV.D: "another human entering the scene, having an impact on the intention of the first
    person" is another, superimposed building block).
  parameters:
    when: {type: table, default: {activity: Facing}, doc: the first person faces the robot}
    result: {type: table, default: {activity: Passing}, doc: distracted}

Peer:
  comment: >-
    The person the robot interacts with. A peer instance in a rule modifies the interaction
    probabilities of the block (seed 002 IV.F: a new interaction peer).
  parameters:
    engagement: {type: number, default: 1.0, doc: factor on dialog success probabilities}
    responsiveness: {type: number, default: 1.0, doc: factor on answer probabilities}

Operator:
  parent: Peer
  comment: A person who may instruct the robot.

UnknownOperator:
  parent: Operator
  comment: A person the robot has not met; less likely to engage with a robot.

KnownOperator:
  parent: Operator
  comment: A person the robot has met before.

Location:
  comment: A place, restricting a rule to the states where a location variable has a value.
  parameters:
    variable: {type: name, default: navigation, doc: the location variable}
    value: {type: name, default: "", doc: its value (default the instance name)}

Region:
  parent: Location
  comment: A region of the navigation modality (seed 002 IV.A).

Item:
  comment: An object the robot manipulates.
  parameters:
    storedAt: {type: name, doc: region where it is fetched}
    graspProbability: {type: probability, default: 1.0, doc: grasp success}

Cup:
  parent: Item
  comment: A cup (seed 002 V).
