# Perception blocks: observation models from similarity metrics (seed 002 IV.C).

Localisation0:
  class: Localisation
  comment: >-
    Region-level laser localisation is reliable; the uncertainty of navigation lies in the
    outcome of drives (glitches, failed grasps), which T models.
  source: "assumption: the laser reports the true region (regions are rooms and spots, metres apart)"
  parameters: {accuracy: 1.0}

SpeechRecognition0:
  class: SpeechRecognition
  comment: Sphinx-4 style recogniser with an experimentally acquired confusion table.
  source: "seed 002 IV.C (experimentally acquired metrics); the counts in data/waiter_speech_confusion.yaml are assumptions"
  parameters:
    utterances:
      NoDialog: ""
      Greeted: hello robot
      WishCup: bring me a cup please
      DestLeft: to the left table please
      DestRight: to the right table please
    confusionTable: data/waiter_speech_confusion.yaml
    actions: [greet, call_out, ask_wish, farewell]

SpeechRecognition2:
  inherits: SpeechRecognition0
  comment: The same recogniser for the answers about the destination (asked at the hand-over spot).
  parameters: {actions: [ask_destination]}

SpeechRecognition3:
  inherits: SpeechRecognition0
  comment: >-
    The destination repeated when the robot asks back (reassurance): the person repeats it
    slowly, stressing the one word that differs ("the LEFT table"), so the two destinations
    confuse less than in the first answer.
  source: "seed 002 V (the robot asks back because it has not sufficiently understood the human); the counts in data/waiter_speech_repeat_confusion.yaml are assumptions"
  parameters:
    confusionTable: data/waiter_speech_repeat_confusion.yaml
    actions: [ask_again]

SpeechRecognition1:
  inherits: SpeechRecognition0
  comment: The same utterances, metric from phonetic distance (no confusion table measured).
  source: "seed 002 IV.C and [17]: phonetic distance correlates with word confusion; sharpness 4 assumed"
  parameters: {confusionTable: ""}

SpeechSilence0:
  class: ConstantPercept
  comment: >-
    Nobody answers unless asked: the recogniser reports silence. Write this rule first and
    refine it with speech-recognition rules where and when the person does answer (the
    later perception rule for a modality wins).
  source: "modelling choice: no utterance is expected unless the robot asked"
  parameters: {variable: dialog, percept: NoDialog}

OutOfView0:
  class: ConstantPercept
  comment: >-
    The camera sees nobody; refine it with activity-recognition rules where the person is
    in view.
  source: "modelling choice: the person is visible only from where rules say so"
  parameters: {variable: activity, percept: Absent}

ActivityRecognition0:
  class: ActivityRecognition
  comment: VooDoo body tracking + SVM activity classification.
  source: "seed 002 IV.C metric form; feature sets and margins are assumptions"
  parameters:
    features:
      Absent: []
      Passing: [upright, walking]
      Facing: [upright, still, torso_to_robot]
      PointLeft: [upright, still, torso_to_robot, arm_raised, arm_left]
      PointRight: [upright, still, torso_to_robot, arm_raised, arm_right]
    margins:
      PointLeft: {PointRight: 0.3, Facing: 1.0}
      PointRight: {Facing: 1.0}
      Passing: {Facing: 1.0}
    alpha: 1.0
    floor: 0.0
