# error: 12:5: unknown key 'untill' in plan 'PICKUP' (did you mean 'until'?)
plans:
  PUT:
    args: [OBJ, DEST, TARGET]
    goal: "PUT {OBJ} ON {DEST}"
    subplans:
      - PICKUP(OBJ)
      - CARRY(OBJ, TARGET)
  PICKUP:
    args: [OBJ]
    primitive: CLOSE_JAWS(0.05, 20)
    untill: JAW_FORCE > 5 then done
  CARRY:
    args: [OBJ, TARGET]
    primitive: MOVE_TO(TARGET, 0.2)
    until: AT(TARGET, 0.005) then done
