g3 1 1 0	# problem unknown
 6 3 1 1 1 	# vars, constraints, objectives, ranges, eqns
 2 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 6 6 6 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 13 6 	# nonzeros in Jacobian, obj. gradient
 3 4	# max name lengths: constraints, variables
 0 0 0 0 0	# common exprs: b,c,o,c1,o1
S0 2 priority
0 3
4 1
S5 1 weight
0 0.5
C0	#c1
o54	# sumlist
3	# (n)
o2	#*
v0	#x[0]
v1	#x[1]
o49	#atan
v2	#x[2]
o2	#*
o2	#*
v3	#x[3]
v4	#x[4]
v5	#x[5]
C1	#c2
o54	# sumlist
4	# (n)
o40	#sinh
v0	#x[0]
o45	#cosh
v1	#x[1]
o37	#tanh
v2	#x[2]
o16	#-
o5	#^
v3	#x[3]
n2
C2	#c3
n0
O0 0	#obj
o54	# sumlist
11	# (n)
o5	#^
o54	# sumlist
3	# (n)
o44	#exp
v0	#x[0]
o43	#log
v3	#x[3]
n-2.1383161679402733
n2
o5	#^
o0	#+
o2	#*
o42	#log10
v2	#x[2]
o39	#sqrt
v5	#x[5]
n-0.2627521968961113
n2
o5	#^
o54	# sumlist
4	# (n)
o41	#sin
v0	#x[0]
o46	#cos
v1	#x[1]
o16	#-
o38	#tan
v4	#x[4]
n-0.6378007559544394
n2
o5	#^
o54	# sumlist
3	# (n)
o40	#sinh
v1	#x[1]
o3	# /
o45	#cosh
v4	#x[4]
o37	#tanh
v5	#x[5]
n-1.9166124142108618
n2
o5	#^
o54	# sumlist
4	# (n)
o51	#asin
v0	#x[0]
o16	#-
o53	#acos
v1	#x[1]
o49	#atan
v2	#x[2]
n-0.41646969554987634
n2
o5	#^
o54	# sumlist
4	# (n)
o50	#asinh
v3	#x[3]
o52	#acosh
v2	#x[2]
o16	#-
o47	#atanh
v4	#x[4]
n-2.1681911990836484
n2
o5	#^
o54	# sumlist
5	# (n)
o15	# abs
o0	#+
v4	#x[4]
n-1
o5	#^
v5	#x[5]
n2.5
o5	#^
n2
v0	#x[0]
o5	#^
v2	#x[2]
v1	#x[1]
n-5.082935312653641
n2
o5	#^
o54	# sumlist
3	# (n)
o3	# /
v3	#x[3]
v5	#x[5]
o16	#-
o5	#^
o2	#*
n-1
v0	#x[0]
n3
n-1.7193076923076922
n2
o5	#^
o0	#+
o35	# if
o23	# le
v0	#x[0]
v1	#x[1]
o2	#*
v0	#x[0]
v1	#x[1]
o5	#^
v0	#x[0]
n2
n-0.18
n2
o5	#^
o0	#+
o35	# if
o21	# and
o23	# le
n1.0
v3	#x[3]
o23	# le
v3	#x[3]
n3.0
o5	#^
v3	#x[3]
n3
v3	#x[3]
n-10.648000000000003
n2
o5	#^
o0	#+
o35	# if
o24	# eq
v2	#x[2]
n5.0
v2	#x[2]
o2	#*
n2
v2	#x[2]
n-3.4
n2
x6	# initial guess
0 0.44999999999999996	#x[0]
1 0.44999999999999996	#x[1]
2 1.8499999999999999	#x[2]
3 2.0500000000000003	#x[3]
4 0.6	#x[4]
5 1.1500000000000001	#x[5]
r	#3 ranges (rhs's)
4 2.506072259536091	#c1
2 -3.4146054177074916	#c2
0 -1.0 5.0	#c3
b	#6 bounds (on variables)
0 -0.9 0.9	#x[0]
0 -0.9 0.9	#x[1]
0 1.1 4.0	#x[2]
0 0.5 4.0	#x[3]
0 -0.9 0.9	#x[4]
0 0.2 3.0	#x[5]
k5	#intermediate Jacobian column lengths
3
6
8
10
12
J0 6	#c1
0 0
1 0
2 0
3 0
4 0
5 0
J1 4	#c2
0 0
1 0
2 0
3 0
J2 3	#c3
0 1
1 1
4 -1
G0 6	#obj
0 0
1 0
2 0
3 0
4 0
5 0
