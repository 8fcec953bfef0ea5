g3 1 1 0	# problem unknown
 10 5 1 0 5 	# vars, constraints, objectives, ranges, eqns
 5 1 0 0 0 0	# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0	# network constraints: nonlinear, linear
 10 10 10 	# nonlinear vars in constraints, objectives, both
 0 0 0 1	# linear network variables; functions; arith, flags
 0 0 0 0 0 	# discrete variables: binary, integer, nonlinear (b,c,o)
 10 10 	# nonzeros in Jacobian, obj. gradient
 5 5	# max name lengths: constraints, variables
 5 0 0 0 0	# common exprs: b,c,o,c1,o1
V10 0 0	#r2[0]
o0	#+
o5	#^
v0	#px[0]
n2
o5	#^
v5	#py[0]
n2
V11 0 0	#r2[1]
o0	#+
o5	#^
v1	#px[1]
n2
o5	#^
v6	#py[1]
n2
V12 0 0	#r2[2]
o0	#+
o5	#^
v2	#px[2]
n2
o5	#^
v7	#py[2]
n2
V13 0 0	#r2[3]
o0	#+
o5	#^
v3	#px[3]
n2
o5	#^
v8	#py[3]
n2
V14 0 0	#r2[4]
o0	#+
o5	#^
v4	#px[4]
n2
o5	#^
v9	#py[4]
n2
C0	#on[0]
v10	#r2[0]
C1	#on[1]
v11	#r2[1]
C2	#on[2]
v12	#r2[2]
C3	#on[3]
v13	#r2[3]
C4	#on[4]
v14	#r2[4]
O0 0	#obj
o54	# sumlist
15	# (n)
o5	#^
o0	#+
v0	#px[0]
n1.0570034110010258
n2
o5	#^
o0	#+
v5	#py[0]
n2.0949049564529885
n2
o5	#^
o0	#+
v10	#r2[0]
n-1
n2
o5	#^
o0	#+
v1	#px[1]
n-0.9056068382391222
n2
o5	#^
o0	#+
v6	#py[1]
n2.5653822799947434
n2
o5	#^
o0	#+
v11	#r2[1]
n-1
n2
o5	#^
o0	#+
v2	#px[2]
n-0.21529202584013518
n2
o5	#^
o0	#+
v7	#py[2]
n0.8058664985244866
n2
o5	#^
o0	#+
v12	#r2[2]
n-1
n2
o5	#^
o0	#+
v3	#px[3]
n2.652006451351759
n2
o5	#^
o0	#+
v8	#py[3]
n-0.04461439913652132
n2
o5	#^
o0	#+
v13	#r2[3]
n-1
n2
o5	#^
o0	#+
v4	#px[4]
n2.7750260493480905
n2
o5	#^
o0	#+
v9	#py[4]
n0.39812589802568477
n2
o5	#^
o0	#+
v14	#r2[4]
n-1
n2
x10	# initial guess
0 -0.4285017055005129	#px[0]
1 0.5528034191195611	#px[1]
2 0.2076460129200676	#px[2]
3 -1.2260032256758795	#px[3]
4 -1.2875130246740452	#px[4]
5 -1.1474524782264943	#py[0]
6 -1.3826911399973718	#py[1]
7 -0.5029332492622433	#py[2]
8 -0.07769280043173935	#py[3]
9 -0.29906294901284236	#py[4]
r	#5 ranges (rhs's)
4 1	#on[0]
4 1	#on[1]
4 1	#on[2]
4 1	#on[3]
4 1	#on[4]
b	#10 bounds (on variables)
3	#px[0]
3	#px[1]
3	#px[2]
3	#px[3]
3	#px[4]
3	#py[0]
3	#py[1]
3	#py[2]
3	#py[3]
3	#py[4]
k9	#intermediate Jacobian column lengths
1
2
3
4
5
6
7
8
9
J0 2	#on[0]
0 0
5 0
J1 2	#on[1]
1 0
6 0
J2 2	#on[2]
2 0
7 0
J3 2	#on[3]
3 0
8 0
J4 2	#on[4]
4 0
9 0
G0 10	#obj
0 0
1 0
2 0
3 0
4 0
5 0
6 0
7 0
8 0
9 0
