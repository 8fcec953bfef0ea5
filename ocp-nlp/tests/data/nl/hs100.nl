g3 1 1 0	# problem unknown
 7 4 1 0 0 	# vars, constraints, objectives, ranges, eqns
 4 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 5 7 5 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 19 7 	# nonzeros in Jacobian, obj. gradient
 3 4	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
C0	#c1
o54	# sumlist
3	# (n)
o2	#*
n-2
o5	#^
v0	#x[0]
n2
o2	#*
n-3
o5	#^
v1	#x[1]
n4
o2	#*
n-4
o5	#^
v3	#x[3]
n2
C1	#c2
o2	#*
n-10
o5	#^
v2	#x[2]
n2
C2	#c3
o0	#+
o16	#-
o5	#^
v1	#x[1]
n2
o2	#*
n-6
o5	#^
v4	#x[5]
n2
C3	#c4
o54	# sumlist
4	# (n)
o2	#*
n-4
o5	#^
v0	#x[0]
n2
o16	#-
o5	#^
v1	#x[1]
n2
o2	#*
o2	#*
n3
v0	#x[0]
v1	#x[1]
o2	#*
n-2
o5	#^
v2	#x[2]
n2
O0 0	#obj
o54	# sumlist
8	# (n)
o5	#^
o0	#+
v0	#x[0]
n-10
n2
o2	#*
n5
o5	#^
o0	#+
v1	#x[1]
n-12
n2
o5	#^
v2	#x[2]
n4
o2	#*
n3
o5	#^
o0	#+
v3	#x[3]
n-11
n2
o2	#*
n10
o5	#^
v5	#x[4]
n6
o2	#*
n7
o5	#^
v4	#x[5]
n2
o5	#^
v6	#x[6]
n4
o16	#-
o2	#*
o2	#*
n4
v4	#x[5]
v6	#x[6]
x7	# initial guess
0 1	#x[0]
1 2	#x[1]
2 0	#x[2]
3 4	#x[3]
4 1	#x[5]
5 0	#x[4]
6 1	#x[6]
r	#4 ranges (rhs's)
2 -127	#c1
2 -282	#c2
2 -196	#c3
2 0	#c4
b	#7 bounds (on variables)
3	#x[0]
3	#x[1]
3	#x[2]
3	#x[3]
3	#x[5]
3	#x[4]
3	#x[6]
k6	#intermediate Jacobian column lengths
4
8
11
13
15
17
J0 5	#c1
0 0
1 0
2 -1
3 0
5 -5
J1 5	#c2
0 -7
1 -3
2 0
3 -1
5 1
J2 4	#c3
0 -23
1 0
4 0
6 8
J3 5	#c4
0 0
1 0
2 0
4 -5
6 11
G0 7	#obj
0 0
1 0
2 0
3 0
4 -10
5 0
6 -8
