# A hospital delivery robot, built from the same knowledge base as the waiter with no new
# Python code: only this YAML and a few scenario-local instances that inherit from the
# knowledge base's blocks and override single parameters.
#
# A nurse at the nurse station asks the robot to bring medication from the pharmacy to a
# patient room. The room numbers "twelve" and "twenty" sound alike, and nurses do not
# point, so the robot must be sure from speech alone (asking again costs annoyance) before
# it fetches the medication and delivers it; a wrong room is a serious mistake.
#
# 5 navigation x 5 dialog x 3 activity states = 75 states, 10 actions.
# Rule positions: [block, location, object, peer, condition, target]; "*" = not given.
name: hospital
description: Bring medication from the pharmacy to the room a nurse names (speech only).
discount: 0.9

variables:
  navigation: [NurseStation, Corridor, Pharmacy, Room12, Room20]
  dialog: [NoDialog, Greeted, WishMedicine, DestRoom12, DestRoom20]
  activity: [Absent, Passing, Facing]

initial:
  navigation: NurseStation
  dialog: NoDialog
  activity: {Absent: 0.6, Passing: 0.4}

labels:
  at_room12: {navigation: Room12}
  at_room20: {navigation: Room20}

rules:
  instances:
    # -- places of this ward (Region instances: their name is the navigation value) --
    NurseStation: {class: Region, comment: Where nurses give orders.}
    Pharmacy: {class: Region, comment: Where medication is handed out.}
    Room12: {class: Region, comment: Patient room 12.}
    Room20: {class: Region, comment: Patient room 20.}
    Medication0:
      class: Item
      source: "assumption: the pharmacist hands the medication over, so it never fails"
      parameters: {storedAt: Pharmacy, graspProbability: 1.0}

    # -- the waiter's blocks, adapted by overriding single parameters --
    OrderRequest0:
      inherits: WishRequest0
      comment: '"What do you need?" - "Please bring the medication."'
      parameters: {outcome: {dialog: WishMedicine}, successProbability: 0.9}
    RoomRequest0:
      inherits: DestinationRequest0
      comment: '"Which room?" answered by speech only.'
      parameters:
        action: ask_room
        condition: {dialog: WishMedicine, activity: Facing}
        answers:
          room12: {effect: {dialog: DestRoom12}, share: 0.5}
          room20: {effect: {dialog: DestRoom20}, share: 0.5}
    RoomAgain0:
      inherits: Reassurance0
      parameters: {repeats: {DestRoom12: {}, DestRoom20: {}}, cost: 3.0}
    FetchMedication0:
      inherits: Fetch0
      parameters: {action: fetch_medication, condition: {dialog: [DestRoom12, DestRoom20]}}
    DeliverRoom12:
      inherits: Deliver0
      parameters:
        action: deliver_room12
        goal: DestRoom12
        wrong: [DestRoom20]
        penalty: 100.0
        afterwards: {dialog: NoDialog}   # the nurse stays at the station
    DeliverRoom20:
      inherits: DeliverRoom12
      parameters: {action: deliver_room20, goal: DestRoom20, wrong: [DestRoom12]}
    WardDrive0:
      inherits: Drive0
      parameters: {glitchRegion: Corridor}
    WardFarewell0:
      inherits: Farewell0
      parameters: {condition: {dialog: [Greeted, WishMedicine]}}
    NurseLeaves0:
      inherits: Leaving0
      comment: A nurse who placed an order does not cancel it by walking away.
      parameters:
        when: {activity: [Passing, Facing], dialog: [NoDialog, Greeted]}
    WardSpeech0:
      inherits: SpeechRecognition1
      comment: Phonetic metric (no confusion table measured on this ward).
      parameters:
        utterances:
          NoDialog: ""
          Greeted: hello robot
          WishMedicine: please bring the medication
          DestRoom12: to room twelve
          DestRoom20: to room twenty
        actions: [greet, ask_wish, ask_room, farewell]
    WardSpeechAgain0:
      inherits: WardSpeech0
      comment: >-
        The room repeated when the robot asks back: said slowly, "twelve" and "twenty" are
        told apart more easily (a sharper phonetic metric).
      source: "seed 002 V (asking back when unsure); sharpness 8 instead of 4 is an assumption"
      parameters: {sharpness: 8.0, actions: [ask_again]}
    WardCamera0:
      inherits: ActivityRecognition0
      parameters: {margins: {Passing: {Facing: 1.0}}}

  apply:
    - [Idle0]
    - [Introduction0, NurseStation, "*", KnownOperator0]     # nurses know the robot
    - [OrderRequest0, NurseStation, "*", KnownOperator0]
    - [RoomRequest0, NurseStation, "*", KnownOperator0]
    - [RoomAgain0, NurseStation]
    - [FetchMedication0, NurseStation, Medication0, "*", "*", Pharmacy]
    - [FetchMedication0, Corridor, Medication0, "*", "*", Pharmacy]
    - [DeliverRoom12, Pharmacy, Medication0, "*", "*", Room12]
    - [DeliverRoom20, Pharmacy, Medication0, "*", "*", Room20]
    - [WardDrive0, "*", "*", "*", "*", NurseStation]
    - [WardFarewell0, NurseStation]
    - [Arrival0]
    - [Attention0]
    - [Interruption0]
    - [NurseLeaves0]
    - [Localisation0]
    - [SpeechSilence0]                 # nobody speaks unless asked ...
    - [WardSpeech0, NurseStation]      # ... by the robot at the nurse station
    - [WardSpeechAgain0, NurseStation] # ... and more clearly when it asks back
    - [OutOfView0]                     # the nurse is seen only ...
    - [WardCamera0, NurseStation]      # ... at the station
