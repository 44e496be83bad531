# error: 8:9: CARRY takes 2 arguments (OBJ, TARGET), not 1
plans:
  PUT:
    args: [OBJ, DEST, TARGET]
    goal: "PUT {OBJ} ON {DEST}"
    subplans:
      - PICKUP(OBJ)
      - CARRY(OBJ)
  PICKUP:
    args: [OBJ]
    primitive: CLOSE_JAWS(0.05, 20)
    until: JAW_FORCE > 5 then done
  CARRY:
    args: [OBJ, TARGET]
    primitive: MOVE_TO(TARGET, 0.2)
    until: AT(TARGET, 0.005) then done
