# error: 11:16: unknown primitive 'CLOSE_JAW' (did you mean 'CLOSE_JAWS'?)
plans:
  PUT:
    args: [OBJ, DEST, TARGET]
    goal: "PUT {OBJ} ON {DEST}"
    subplans:
      - PICKUP(OBJ)
      - CARRY(OBJ, TARGET)
  PICKUP:
    args: [OBJ]
    primitive: CLOSE_JAW(0.05, 20)
    until: JAW_FORCE > 5 then done
  CARRY:
    args: [OBJ, TARGET]
    primitive: MOVE_TO(TARGET, 0.2)
    until: AT(TARGET, 0.005) then done
