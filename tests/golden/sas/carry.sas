begin_version
3
end_version
begin_metric
0
end_metric
12
begin_variable
var0
-1
2
Atom open(hall, base)
NegatedAtom open(hall, base)
end_variable
begin_variable
var1
-1
2
Atom open(hall, lab)
NegatedAtom open(hall, lab)
end_variable
begin_variable
var2
-1
2
Atom open(base, hall)
NegatedAtom open(base, hall)
end_variable
begin_variable
var3
-1
2
Atom open(lab, hall)
NegatedAtom open(lab, hall)
end_variable
begin_variable
var4
-1
3
Atom at(rover, base)
Atom at(rover, hall)
Atom at(rover, lab)
end_variable
begin_variable
var5
-1
2
Atom hand1(rover, box)
NegatedAtom hand1(rover, box)
end_variable
begin_variable
var6
-1
2
Atom hand1(rover, drill)
NegatedAtom hand1(rover, drill)
end_variable
begin_variable
var7
-1
2
Atom hand2(rover, box)
NegatedAtom hand2(rover, box)
end_variable
begin_variable
var8
-1
4
Atom lies(box, base)
Atom lies(box, hall)
Atom lies(box, lab)
<none of those>
end_variable
begin_variable
var9
-1
2
Atom hand2(rover, drill)
NegatedAtom hand2(rover, drill)
end_variable
begin_variable
var10
-1
4
Atom lies(drill, base)
Atom lies(drill, hall)
Atom lies(drill, lab)
<none of those>
end_variable
begin_variable
var11
-1
2
Atom charged(drill)
NegatedAtom charged(drill)
end_variable
0
begin_state
1
1
1
1
1
1
1
1
0
1
2
1
end_state
begin_goal
2
8 2
11 0
end_goal
31
begin_operator
drop1 rover box base
1
4 0
2
0 8 -1 0
0 5 0 1
1
end_operator
begin_operator
drop1 rover box hall
1
4 1
2
0 8 -1 1
0 5 0 1
1
end_operator
begin_operator
drop1 rover box lab
1
4 2
2
0 8 -1 2
0 5 0 1
1
end_operator
begin_operator
drop1 rover drill base
1
4 0
2
0 10 -1 0
0 6 0 1
1
end_operator
begin_operator
drop1 rover drill hall
1
4 1
2
0 10 -1 1
0 6 0 1
1
end_operator
begin_operator
drop1 rover drill lab
1
4 2
2
0 10 -1 2
0 6 0 1
1
end_operator
begin_operator
drop2 rover box base
1
4 0
2
0 8 -1 0
0 7 0 1
1
end_operator
begin_operator
drop2 rover box hall
1
4 1
2
0 8 -1 1
0 7 0 1
1
end_operator
begin_operator
drop2 rover box lab
1
4 2
2
0 8 -1 2
0 7 0 1
1
end_operator
begin_operator
drop2 rover drill base
1
4 0
2
0 10 -1 0
0 9 0 1
1
end_operator
begin_operator
drop2 rover drill hall
1
4 1
2
0 10 -1 1
0 9 0 1
1
end_operator
begin_operator
drop2 rover drill lab
1
4 2
2
0 10 -1 2
0 9 0 1
1
end_operator
begin_operator
move rover base hall
1
2 0
1
0 4 0 1
1
end_operator
begin_operator
move rover hall base
1
0 0
1
0 4 1 0
1
end_operator
begin_operator
move rover hall lab
1
1 0
1
0 4 1 2
1
end_operator
begin_operator
move rover lab hall
1
3 0
1
0 4 2 1
1
end_operator
begin_operator
open-door rover hall base
1
4 1
2
0 2 -1 0
0 0 1 0
1
end_operator
begin_operator
open-door rover hall lab
1
4 1
2
0 1 1 0
0 3 -1 0
1
end_operator
begin_operator
pick1 rover box base
2
4 0
6 1
2
0 8 0 3
0 5 1 0
1
end_operator
begin_operator
pick1 rover box hall
2
4 1
6 1
2
0 8 1 3
0 5 1 0
1
end_operator
begin_operator
pick1 rover box lab
2
4 2
6 1
2
0 8 2 3
0 5 1 0
1
end_operator
begin_operator
pick1 rover drill base
2
4 0
5 1
2
0 10 0 3
0 6 1 0
1
end_operator
begin_operator
pick1 rover drill hall
2
4 1
5 1
2
0 10 1 3
0 6 1 0
1
end_operator
begin_operator
pick1 rover drill lab
2
4 2
5 1
2
0 10 2 3
0 6 1 0
1
end_operator
begin_operator
pick2 rover box base
2
4 0
9 1
2
0 8 0 3
0 7 1 0
1
end_operator
begin_operator
pick2 rover box hall
2
4 1
9 1
2
0 8 1 3
0 7 1 0
1
end_operator
begin_operator
pick2 rover box lab
2
4 2
9 1
2
0 8 2 3
0 7 1 0
1
end_operator
begin_operator
pick2 rover drill base
2
4 0
7 1
2
0 10 0 3
0 9 1 0
1
end_operator
begin_operator
pick2 rover drill hall
2
4 1
7 1
2
0 10 1 3
0 9 1 0
1
end_operator
begin_operator
pick2 rover drill lab
2
4 2
7 1
2
0 10 2 3
0 9 1 0
1
end_operator
begin_operator
recharge rover
5
4 0
5 1
6 1
7 1
9 1
1
1 10 0 11 -1 0
1
end_operator
0
