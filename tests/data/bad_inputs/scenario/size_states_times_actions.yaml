# error: 2:1: 100,000 states x 201 actions: the transitions alone would store 20,100,000 non-zeros; the limit is 20,000,000 (raise it with --max-nonzeros N or POMDPC_MAX_NONZEROS)
name: wide
discount: 0.95
variables:
  a: [a0, a1, a2, a3, a4, a5, a6, a7, a8, a9]
  b: [b0, b1, b2, b3, b4, b5, b6, b7, b8, b9]
  c: [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9]
  d: [d0, d1, d2, d3, d4, d5, d6, d7, d8, d9]
  e: [e0, e1, e2, e3, e4, e5, e6, e7, e8, e9]
actions: [act0, act1, act2, act3, act4, act5, act6, act7, act8, act9, act10, act11, act12, act13, act14, act15, act16, act17, act18, act19, act20, act21, act22, act23, act24, act25, act26, act27, act28, act29, act30, act31, act32, act33, act34, act35, act36, act37, act38, act39, act40, act41, act42, act43, act44, act45, act46, act47, act48, act49, act50, act51, act52, act53, act54, act55, act56, act57, act58, act59, act60, act61, act62, act63, act64, act65, act66, act67, act68, act69, act70, act71, act72, act73, act74, act75, act76, act77, act78, act79, act80, act81, act82, act83, act84, act85, act86, act87, act88, act89, act90, act91, act92, act93, act94, act95, act96, act97, act98, act99, act100, act101, act102, act103, act104, act105, act106, act107, act108, act109, act110, act111, act112, act113, act114, act115, act116, act117, act118, act119, act120, act121, act122, act123, act124, act125, act126, act127, act128, act129, act130, act131, act132, act133, act134, act135, act136, act137, act138, act139, act140, act141, act142, act143, act144, act145, act146, act147, act148, act149, act150, act151, act152, act153, act154, act155, act156, act157, act158, act159, act160, act161, act162, act163, act164, act165, act166, act167, act168, act169, act170, act171, act172, act173, act174, act175, act176, act177, act178, act179, act180, act181, act182, act183, act184, act185, act186, act187, act188, act189, act190, act191, act192, act193, act194, act195, act196, act197, act198, act199, act200]
