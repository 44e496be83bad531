plans:
  PICKUP:
    args: [OBJ]
    primitive: CLOSE_JAWS(0.05, 20)
    until: JAW_FORCE > 5 then done
