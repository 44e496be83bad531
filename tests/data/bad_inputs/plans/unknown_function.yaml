# error: 16:12: unknown function 'ARIVED' (did you mean 'ARRIVED'?)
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
    until: JAW_FORCE > 5 then done
  CARRY:
    args: [OBJ, TARGET]
    primitive: MOVE_TO(TARGET, 0.2)
    until: ARIVED(0.005) then done
